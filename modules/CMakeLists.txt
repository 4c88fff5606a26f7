# Selector modules (capi/include/intentnav/intentnav_selector_module.h): shared libraries the
# core loads with dlopen when a configuration names them, each with its own dependencies and
# Debian package. Built into ${INTENTNAV_BUILD_MODULE_DIR} (lib/intentnav/modules of the build
# tree), where the build tree's binaries find them as they would in an install.
if(INTENTNAV_WITH_TORCH)
  add_subdirectory(learned)
endif()
# The VLM selector needs libcurl (libcurl4-openssl-dev); without it the build goes on without
# the module, as a build without libtorch goes on without the learned one.
find_package(CURL QUIET)
if(CURL_FOUND)
  add_subdirectory(vlm)
else()
  message(STATUS "libcurl not found: no 'vlm' selector module (install libcurl4-openssl-dev)")
endif()
