# The C++ core, compiled once and linked into both the shared and the static library.
add_library(intentnav_core OBJECT
  src/core/status.cpp
  src/core/log.cpp
  src/codec/png_codec.cpp
  src/codec/jpeg_codec.cpp
  src/config/yaml_config.cpp
  src/config/config_file.cpp
  src/config/echo.cpp
  src/map/tiled_grid.cpp
  src/map/bev_map.cpp
  src/map/depth_image.cpp
  src/map/depth_preprocessing.cpp
  src/map/depth_integrator.cpp
  src/map/lidar_integrator.cpp
  src/frontier/frontier_extractor.cpp
  src/runtime/pose_history.cpp
  src/runtime/navigator.cpp
  src/runtime/map_ingest.cpp
  src/runtime/search_space.cpp
  src/runtime/decision_loop.cpp
  src/runtime/decision_request.cpp
  src/runtime/selection_worker.cpp
  src/runtime/decision_scheduler.cpp
  src/runtime/panorama_reprojection.cpp
  src/runtime/latency_stats.cpp
  src/runtime/waypoint_follower.cpp
  src/planning/geodesic_field.cpp
  src/candidates/geometry_feature.cpp
  src/candidates/visual_memory.cpp
  src/candidates/candidate_set.cpp
  src/policy/prompt.cpp
  src/policy/learned_inputs.cpp
  src/policy/selector.cpp
  src/policy/selector_input.cpp
  src/policy/selector_request.cpp
  src/policy/selector_module.cpp
  src/policy/default_model_dir.cpp
  src/render/bev_renderer.cpp
  src/planning/grid_planner.cpp
  src/planning/path_follower.cpp
  src/planning/footprint_checker.cpp
  src/target/target_verifier.cpp
  src/target/lidar_target_locator.cpp
)
# capi/include: the C structs that selectors behind the C boundary (plug-ins, modules) see.
target_include_directories(intentnav_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/capi/include>)
target_link_libraries(intentnav_core PUBLIC Eigen3::Eigen opencv_core opencv_imgproc yaml-cpp Threads::Threads)
# PNG and JPEG (codec/) with Debian's libpng and libjpeg-turbo instead of opencv_imgcodecs,
# which brings 139 libraries (GDAL, JPEG-XL, ...) into every process. PRIVATE: no
# public header includes png.h or jpeglib.h; the link dependency still reaches both libraries.
target_link_libraries(intentnav_core PRIVATE PNG::PNG JPEG::JPEG)

# FCL 0.7 (Debian libfcl-dev) for footprint collision checks. Its CMake config exports the
# imported target `fcl` (dragging in ccd, octomap, Eigen); GLOBAL so capi/ and tests/ can link
# what intentnav_core passes on. pkg-config is the fallback for installs without the config;
# its cflags are not used because they carry -std=c++11.
find_package(fcl 0.7 QUIET GLOBAL)
if(NOT TARGET fcl)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FCL_PC REQUIRED fcl>=0.7)
  add_library(fcl INTERFACE IMPORTED GLOBAL)
  target_include_directories(fcl INTERFACE ${FCL_PC_INCLUDE_DIRS})
  target_link_libraries(fcl INTERFACE ${FCL_PC_LINK_LIBRARIES})
endif()
# PRIVATE: no public header includes FCL; the link dependency still reaches both libraries.
target_link_libraries(intentnav_core PRIVATE fcl)

# Selector modules are loaded with dlopen (policy/selector_module.cpp); the core links none
# of their dependencies. The default `selection.model` is the installed model when present
# at run time, else the one in the source tree (policy::DefaultModelDir).
target_link_libraries(intentnav_core PUBLIC ${CMAKE_DL_LIBS})
target_compile_definitions(intentnav_core PRIVATE
  INTENTNAV_INSTALLED_MODEL_DIR="${INTENTNAV_INSTALLED_MODEL_DIR}"
  INTENTNAV_SOURCE_MODEL_DIR="${INTENTNAV_SOURCE_MODEL_DIR}"
  INTENTNAV_INSTALLED_MODULE_DIR="${INTENTNAV_INSTALLED_MODULE_DIR}")
