# Selector modules (capi/include/intentnav/intentnav_selector_module.h): shared libraries the
# core loads with dlopen when a configuration names them, each with its own dependencies and
# Debian package. Built into ${INTENTNAV_BUILD_MODULE_DIR} (lib/intentnav/modules of the build
# tree), where the build tree's binaries find them as they would in an install.
if(INTENTNAV_WITH_TORCH)
  add_subdirectory(learned)
endif()
add_subdirectory(vlm)
