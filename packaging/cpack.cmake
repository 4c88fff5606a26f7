# Debian packages (cpack -G DEB from the build directory):
#   libintentnav0      the core shared library (component runtime): no libtorch, no DDS
#   libintentnav-dev   headers (the C API, the selector-module ABI), libintentnav.a, the
#                      CMake package and intentnav.pc (dev)
#   intentnav-learned  the learned selector module and its model (learned; libtorch builds)
#   intentnav-vlm      the VLM selector module, a chat-completions client (vlm; libcurl)
#   intentnav-tools    the intentnav-sim CLI (tools)
# Shared-library dependencies come from dpkg-shlibdeps; the -dev package names what the
# static library and the CMake package's find_dependency calls need.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME intentnav)
set(CPACK_PACKAGE_VENDOR "IntentNav")
set(CPACK_PACKAGE_CONTACT "IntentNav maintainers <maintainers@intentnav.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev tools)
if(TARGET intentnav-learned)
  list(APPEND CPACK_COMPONENTS_ALL learned)
endif()
if(TARGET intentnav-vlm)
  list(APPEND CPACK_COMPONENTS_ALL vlm)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION libs)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME libintentnav0)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libintentnav-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
  "libintentnav0 (= ${PROJECT_VERSION}), libopencv-dev, libpng-dev, libjpeg-dev, libyaml-cpp-dev, libfcl-dev, pkg-config")
# The learned module: libtorch comes from dpkg-shlibdeps; the core it plugs into by version.
set(CPACK_DEBIAN_LEARNED_PACKAGE_NAME intentnav-learned)
set(CPACK_DEBIAN_LEARNED_PACKAGE_SECTION science)
set(CPACK_DEBIAN_LEARNED_PACKAGE_DEPENDS "libintentnav0 (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_LEARNED_DESCRIPTION
  "IntentNav SDK: the learned selector module (libtorch) and the shipped model")
# The VLM module: libcurl comes from dpkg-shlibdeps (only this package depends on it).
set(CPACK_DEBIAN_VLM_PACKAGE_NAME intentnav-vlm)
set(CPACK_DEBIAN_VLM_PACKAGE_SECTION science)
set(CPACK_DEBIAN_VLM_PACKAGE_DEPENDS "libintentnav0 (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_VLM_DESCRIPTION
  "IntentNav SDK: the VLM selector module (an OpenAI-compatible chat-completions client)")
# The simulator benchmarks the learned selector by default when it is installed.
set(CPACK_DEBIAN_TOOLS_PACKAGE_SUGGESTS intentnav-learned)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME intentnav-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION science)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "IntentNav object-navigation SDK: the C API shared library")
set(CPACK_COMPONENT_DEV_DESCRIPTION "IntentNav SDK: headers, static library, CMake and pkg-config files")
set(CPACK_COMPONENT_TOOLS_DESCRIPTION "IntentNav SDK: the intentnav-sim synthetic-world benchmark CLI")
include(CPack)
