# The simulator, one folder per concern; each folder belongs to one library, and its headers
# are under include/intentnav/sim/<folder>/:
#   world/                            intentnav_sim
#   episodes/                         intentnav_sim_tasks
#   closed_loop/ benchmark/ training/ intentnav_sim_bench
#   can/                              intentnav_sim_can (simulated CAN bases, pty pairs)
#   capi/                             libintentnav-sim.so: the simulator's C API
#   tools/                            the intentnav-sim CLI (one *_command.cpp per subcommand)
# None of the C++ headers is installed: the intentnav-sim tool, libintentnav-sim and its one
# C header (capi/include/intentnav/intentnav_sim.h) are.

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

# can/: the test doubles of the CAN adapters: simulated AgileX and CiA 402 mecanum bases
# answering on any FrameTransport, and pty pairs for slcan without an adapter. Never in
# libintentnav; the C++ tests, samples and benchmarks link this, C programs reach it through
# libintentnav-sim.
add_library(intentnav_sim_can STATIC
  can/simulated_agilex_base.cpp
  can/simulated_cia402_drive.cpp
  can/simulated_can_base.cpp
  can/pty_pair.cpp
)
target_include_directories(intentnav_sim_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(intentnav_sim_can PUBLIC intentnav_can)

# capi/: libintentnav-sim.so.MAJOR, the simulator's C API (episodes in the houses, the
# simulated CAN base as a transport plug-in). Self-contained: it links its own copy of what
# it needs from the core (hidden, like libintentnav's), exports only intentnav_sim_*, and
# shares only intentnav.h's types with libintentnav.
add_library(intentnav_sim_shared SHARED
  capi/src/sim_errors_capi.cpp
  capi/src/sim_can_base_capi.cpp
  capi/src/sim_episode_capi.cpp
)
target_include_directories(intentnav_sim_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/capi/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/capi/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(intentnav_sim_shared PRIVATE intentnav_sim_bench intentnav_sim_can)
# --as-needed: of the simulator libraries' dependencies (videoio for the benchmark's videos)
# only those the C API's objects use are recorded.
target_link_options(intentnav_sim_shared PRIVATE -Wl,--as-needed
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/src/intentnav_sim.map")
if(NOT INTENTNAV_SANITIZE)
  target_link_options(intentnav_sim_shared PRIVATE "-Wl,--no-undefined")
endif()
set_target_properties(intentnav_sim_shared PROPERTIES
  OUTPUT_NAME intentnav-sim
  EXPORT_NAME intentnav_sim
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/src/intentnav_sim.map)
add_library(IntentNav::intentnav_sim ALIAS intentnav_sim_shared)
# Installed as its own components: the library (sim: Debian libintentnav-sim1) and its header
# with the CMake targets and pkg-config file (simdev: libintentnav-sim-dev), so a program
# that only navigates never pulls in the simulator. IntentNavConfig.cmake includes the
# targets when they are installed (IntentNav::intentnav_sim).
install(TARGETS intentnav_sim_shared EXPORT IntentNavSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sim NAMELINK_COMPONENT simdev)
install(FILES capi/include/intentnav/intentnav_sim.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/intentnav COMPONENT simdev)
install(EXPORT IntentNavSimTargets NAMESPACE IntentNav::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/IntentNav COMPONENT simdev)
file(RELATIVE_PATH INTENTNAV_PC_PREFIX_REL /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" INTENTNAV_PC_PREFIX_REL "${INTENTNAV_PC_PREFIX_REL}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/capi/intentnav-sim.pc.in
  ${CMAKE_CURRENT_BINARY_DIR}/intentnav-sim.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/intentnav-sim.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT simdev)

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
