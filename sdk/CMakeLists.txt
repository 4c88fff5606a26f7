# The C++ core, compiled once and linked into both the shared and the static library.
add_library(intentnav_core OBJECT
  src/core/status.cpp
  src/core/log.cpp
  src/config/yaml_config.cpp
  src/map/tiled_grid.cpp
  src/map/bev_map.cpp
  src/map/depth_image.cpp
  src/map/depth_preprocessing.cpp
  src/map/depth_integrator.cpp
  src/map/lidar_integrator.cpp
  src/frontier/frontier_extractor.cpp
  src/runtime/pose_history.cpp
  src/runtime/navigator.cpp
  src/runtime/decision_scheduler.cpp
  src/runtime/panorama_reprojection.cpp
  src/eval/geodesic_field.cpp
  src/candidates/geometry_feature.cpp
  src/candidates/visual_memory.cpp
  src/candidates/candidate_set.cpp
  src/policy/prompt.cpp
  src/policy/selector.cpp
  src/render/bev_renderer.cpp
  src/planning/grid_planner.cpp
  src/planning/path_follower.cpp
  src/target/target_verifier.cpp
  src/target/lidar_target_locator.cpp
  src/eval/episode_metrics.cpp
)
target_include_directories(intentnav_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(intentnav_core PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp Threads::Threads)
