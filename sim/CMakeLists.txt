# Synthetic worlds: the analytic box scene used by tests and the mapping sample, seeded
# procedural houses (ProcTHOR-style) built on it, the RGB-D / semantic renderer, the
# simulated detector and sensor noise. Depends only on the core's headers, not its library.
add_library(intentnav_sim STATIC
  src/box_scene.cpp
  src/scene_renderer.cpp
  src/house_appearance.cpp
  src/house_generator.cpp
  src/house_render.cpp
  src/simulated_detector.cpp
  src/sensor_noise.cpp
)
target_include_directories(intentnav_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The sim shares the core's vocabulary types (poses, intrinsics) but not its internals.
target_include_directories(intentnav_sim PUBLIC ${PROJECT_SOURCE_DIR}/sdk/include)
target_link_libraries(intentnav_sim PUBLIC Eigen3::Eigen opencv_core PRIVATE opencv_imgproc)

# Tasks on top of the world: the agent's grid, agents, ObjectNav episodes, the episode
# runner. They use the SDK's eval module (geodesic fields, metrics), so they link the static
# core; the mapping sample links only intentnav_sim and the shared C API library.
find_package(nlohmann_json 3 REQUIRED)
add_library(intentnav_sim_tasks STATIC
  tasks/world_grid.cpp
  tasks/agent.cpp
  tasks/episode_generator.cpp
  tasks/episode_io.cpp
  tasks/episode_runner.cpp
)
target_link_libraries(intentnav_sim_tasks PUBLIC intentnav_sim intentnav_static
  PRIVATE nlohmann_json::nlohmann_json)

# The closed-loop benchmark: the SDK's Navigator and WaypointFollower driven through
# episodes in the houses (one navigator per worker thread), scored with the eval metrics,
# with final-map PNGs and RGB | BEV videos (OpenCV videoio, MJPG in .avi).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(intentnav_sim_bench STATIC
  tasks/house_world.cpp
  tasks/closed_loop.cpp
  tasks/sensor_feed.cpp
  tasks/velocity_loop.cpp
  tasks/benchmark.cpp
  tasks/episode_outcome.cpp
  tasks/benchmark_report.cpp
  tasks/episode_media.cpp
  tasks/demonstrator.cpp
  tasks/intent_labeling.cpp
  tasks/training_corpus.cpp
  tasks/soak.cpp
)
target_link_libraries(intentnav_sim_bench PUBLIC intentnav_sim_tasks opencv_core opencv_videoio
  Threads::Threads PRIVATE opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)

find_package(CLI11 REQUIRED)
add_executable(intentnav-sim tools/intentnav_sim_main.cpp tools/demos_command.cpp
  tools/label_command.cpp tools/soak_command.cpp)
target_link_libraries(intentnav-sim PRIVATE intentnav_sim_bench intentnav_sim_tasks opencv_imgcodecs
  opencv_imgproc CLI11::CLI11)
include(GNUInstallDirs)
install(TARGETS intentnav-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

# Soak in CI: a bounded run of one Navigator through episode after episode (the 100k-action
# soak is a documented command). Sanitizer allocators hold freed memory in quarantine, so
# there the run is shorter and leaks are LeakSanitizer's to find, not the RSS check's.
if(BUILD_TESTING)
  if(INTENTNAV_SANITIZE)
    set(_soak_args --steps 400 --sample-every 100)
  else()
    set(_soak_args --steps 3000 --sample-every 100 --max-growth-mb 8)
  endif()
  add_test(NAME soak_short
    COMMAND intentnav-sim soak ${_soak_args} --split val --houses 4
            --config ${PROJECT_SOURCE_DIR}/configs/habitat_sim.yaml
            --out ${CMAKE_CURRENT_BINARY_DIR}/soak_short)
  set_tests_properties(soak_short PROPERTIES TIMEOUT 900)
endif()
