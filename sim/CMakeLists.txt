# The simulator, one folder per concern; each folder belongs to one library, and its headers
# are under include/intentnav/sim/<folder>/:
#   world/                            intentnav_sim
#   episodes/                         intentnav_sim_tasks
#   closed_loop/ benchmark/ training/ intentnav_sim_bench
#   tools/                            the intentnav-sim CLI (one *_command.cpp per subcommand)
# None of the headers is installed: only the intentnav-sim tool is.

# world/: the analytic box scene used by tests and the mapping sample, seeded procedural
# houses (ProcTHOR-style) built on it, the RGB-D / semantic renderer, the simulated detector
# and sensor noise. Depends only on the core's headers, not its library.
add_library(intentnav_sim STATIC
  world/box_scene.cpp
  world/scene_renderer.cpp
  world/house_appearance.cpp
  world/house_layout.cpp
  world/house_furnishing.cpp
  world/house_generator.cpp
  world/house_render.cpp
  world/simulated_detector.cpp
  world/sensor_noise.cpp
)
target_include_directories(intentnav_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The sim shares the core's vocabulary types (poses, intrinsics) but not its internals.
target_include_directories(intentnav_sim PUBLIC ${PROJECT_SOURCE_DIR}/sdk/include)
target_link_libraries(intentnav_sim PUBLIC Eigen3::Eigen opencv_core PRIVATE opencv_imgproc)

# episodes/: tasks on top of the world: the agent's grid, agents, ObjectNav episodes, the
# episode metrics (SR, SPL, ..., scored only here), the episode runner. They use the SDK's
# geodesic fields, so they link the static core; the mapping sample links only intentnav_sim
# and the shared C API library.
find_package(nlohmann_json 3 REQUIRED)
add_library(intentnav_sim_tasks STATIC
  episodes/world_grid.cpp
  episodes/agent.cpp
  episodes/episode_generator.cpp
  episodes/episode_io.cpp
  episodes/episode_metrics.cpp
  episodes/episode_runner.cpp
)
target_link_libraries(intentnav_sim_tasks PUBLIC intentnav_sim intentnav_static
  PRIVATE nlohmann_json::nlohmann_json)

# The closed loop and what is built on it, with the SDK's Navigator and WaypointFollower
# driven through episodes in the houses:
#   closed_loop/: one episode (sensor feed, discrete and velocity loops, how it ended);
#   benchmark/:   episodes on worker threads (one navigator each), scored, reported, with
#                 final-map PNGs and RGB | BEV videos (OpenCV videoio, MJPG in .avi); the soak;
#   training/:    the human-like demonstrator, intent labelling and the training corpus.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(intentnav_sim_bench STATIC
  closed_loop/house_world.cpp
  closed_loop/sensor_feed.cpp
  closed_loop/closed_loop.cpp
  closed_loop/velocity_loop.cpp
  closed_loop/episode_outcome.cpp
  benchmark/benchmark.cpp
  benchmark/benchmark_report.cpp
  benchmark/module_options.cpp
  benchmark/episode_media.cpp
  benchmark/soak.cpp
  training/demonstrator.cpp
  training/intent_labeling.cpp
  training/training_corpus.cpp
)
target_link_libraries(intentnav_sim_bench PUBLIC intentnav_sim_tasks opencv_core opencv_videoio
  Threads::Threads PRIVATE opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)

find_package(CLI11 REQUIRED)
add_executable(intentnav-sim
  tools/intentnav_sim_main.cpp
  tools/command_support.cpp
  tools/house_command.cpp
  tools/render_command.cpp
  tools/episodes_command.cpp
  tools/run_command.cpp
  tools/score_command.cpp
  tools/bench_command.cpp
  tools/demos_command.cpp
  tools/label_command.cpp
  tools/soak_command.cpp
)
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
