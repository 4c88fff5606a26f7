# Debian packages (cpack -G DEB from the build directory):
#   libintentnav1      the core shared library (component runtime): no libtorch, no DDS,
#                      no simulator or test double
#   libintentnav-dev   headers (the C API, the selector-module ABI), libintentnav.a, the
#                      CMake package and intentnav.pc (dev)
#   libintentnav-sim1  the simulator's C API library, libintentnav-sim.so.1 (sim): episodes in
#                      the synthetic houses and the simulated CAN bases, for samples and tests
#   libintentnav-sim-dev  its header intentnav_sim.h, CMake targets and intentnav-sim.pc (simdev)
#   intentnav-learned  the learned selector module and its model (learned; libtorch builds)
#   intentnav-vlm      the VLM selector module, a chat-completions client (vlm; libcurl)
#   intentnav-tools    the intentnav-sim CLI (tools)
#   libintentnav-dds1  the C API of the ROS 2 / Unitree DDS adapters: libintentnav-dds.so.1,
#                      its header, development link, CMake targets and intentnav-dds.pc
#                      (dds; INTENTNAV_WITH_DDS builds). Of the SDK's own packages only this
#                      one and the next need Cyclone DDS.
#   libintentnav-sim-dds1  the simulated ROS 2 and Unitree robots (test doubles of the robots
#                      libintentnav-dds talks to): libintentnav-sim-dds.so.1, its header,
#                      development link, CMake targets and intentnav-sim-dds.pc (simdds)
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
set(CPACK_COMPONENTS_ALL runtime dev tools sim simdev)
if(TARGET intentnav-learned)
  list(APPEND CPACK_COMPONENTS_ALL learned)
endif()
if(TARGET intentnav_dds_capi)
  list(APPEND CPACK_COMPONENTS_ALL dds)
endif()
if(TARGET intentnav_sim_dds_shared)
  list(APPEND CPACK_COMPONENTS_ALL simdds)
endif()
if(TARGET intentnav-vlm)
  list(APPEND CPACK_COMPONENTS_ALL vlm)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# libintentnav-dds links libintentnav.so.1 of this build (not an installed package yet):
# dpkg-shlibdeps finds it here, and the dependency on libintentnav1 is named below.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${PROJECT_BINARY_DIR}/capi ${PROJECT_BINARY_DIR}/sim)
set(CPACK_DEBIAN_PACKAGE_SECTION libs)
# Library packages carry the SONAME's major (Debian policy 8.1).
set(_so ${PROJECT_VERSION_MAJOR})
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME libintentnav${_so})
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libintentnav-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
  "libintentnav${_so} (= ${PROJECT_VERSION}), libopencv-dev, libpng-dev, libjpeg-dev, libyaml-cpp-dev, libfcl-dev, pkg-config")
# The learned module: libtorch comes from dpkg-shlibdeps; the core it plugs into by version.
set(CPACK_DEBIAN_LEARNED_PACKAGE_NAME intentnav-learned)
set(CPACK_DEBIAN_LEARNED_PACKAGE_SECTION science)
set(CPACK_DEBIAN_LEARNED_PACKAGE_DEPENDS "libintentnav${_so} (= ${PROJECT_VERSION})")
# The simulator's C API: self-contained at run time (shlibdeps); the -dev package needs the
# core's headers (intentnav_sim.h includes intentnav.h).
set(CPACK_DEBIAN_SIM_PACKAGE_NAME libintentnav-sim${_so})
set(CPACK_DEBIAN_SIM_PACKAGE_SECTION science)
set(CPACK_DEBIAN_SIMDEV_PACKAGE_NAME libintentnav-sim-dev)
set(CPACK_DEBIAN_SIMDEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_SIMDEV_PACKAGE_DEPENDS
  "libintentnav-sim${_so} (= ${PROJECT_VERSION}), libintentnav-dev (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_SIM_DESCRIPTION
  "IntentNav SDK: the simulator's C API (synthetic ObjectNav episodes, simulated CAN bases)")
set(CPACK_COMPONENT_SIMDEV_DESCRIPTION
  "IntentNav SDK: the simulator's C header, CMake targets and pkg-config file")
set(CPACK_COMPONENT_LEARNED_DESCRIPTION
  "IntentNav SDK: the learned selector module (libtorch) and the shipped model")
# The DDS adapters: Cyclone DDS comes from dpkg-shlibdeps, the core by version.
set(CPACK_DEBIAN_DDS_PACKAGE_NAME libintentnav-dds1)
set(CPACK_DEBIAN_DDS_PACKAGE_DEPENDS "libintentnav1 (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_DDS_DESCRIPTION
  "IntentNav SDK: C API of the ROS 2 (/way_point, /state_estimation) and Unitree Go2/G1 adapters over Cyclone DDS")
# The simulated DDS robots: Cyclone DDS and libintentnav-sim from dpkg-shlibdeps; the header
# includes intentnav_dds.h and intentnav_sim.h, so it needs both packages by version.
set(CPACK_DEBIAN_SIMDDS_PACKAGE_NAME libintentnav-sim-dds${_so})
set(CPACK_DEBIAN_SIMDDS_PACKAGE_SECTION science)
set(CPACK_DEBIAN_SIMDDS_PACKAGE_DEPENDS
  "libintentnav-sim${_so} (= ${PROJECT_VERSION}), libintentnav-sim-dev (= ${PROJECT_VERSION}), libintentnav-dds${_so} (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_SIMDDS_DESCRIPTION
  "IntentNav SDK: simulated ROS 2 (/way_point robot) and Unitree Go2/G1 robots over Cyclone DDS, for samples and tests")
# The VLM module: libcurl comes from dpkg-shlibdeps (only this package depends on it).
set(CPACK_DEBIAN_VLM_PACKAGE_NAME intentnav-vlm)
set(CPACK_DEBIAN_VLM_PACKAGE_SECTION science)
set(CPACK_DEBIAN_VLM_PACKAGE_DEPENDS "libintentnav1 (= ${PROJECT_VERSION})")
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
