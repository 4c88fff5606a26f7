# Selector modules for the module loader's tests, written in C99 against the installed
# header alone (tests/policy/test_modules), plus a file that is not a library. They live in
# their own directory, reached through INTENTNAV_MODULE_PATH, never the build's module one.
set(INTENTNAV_TEST_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR}/test_modules)
set(INTENTNAV_TEST_MODULES)
foreach(_m uniform wrong_abi no_entry)
  string(REPLACE "_" "" _name ${_m})
  add_library(intentnav_test_module_${_name} MODULE policy/test_modules/${_m}_module.c)
  target_include_directories(intentnav_test_module_${_name} PRIVATE
    ${PROJECT_SOURCE_DIR}/capi/include)
  set_target_properties(intentnav_test_module_${_name} PROPERTIES
    PREFIX "lib" OUTPUT_NAME "intentnav-${_name}" SUFFIX ".so.${PROJECT_VERSION_MAJOR}"
    LIBRARY_OUTPUT_DIRECTORY ${INTENTNAV_TEST_MODULE_DIR})
  list(APPEND INTENTNAV_TEST_MODULES intentnav_test_module_${_name})
endforeach()
# The uniform module with the table of an older header of the same ABI (no last_timing).
add_library(intentnav_test_module_shorttable MODULE policy/test_modules/uniform_module.c)
target_include_directories(intentnav_test_module_shorttable PRIVATE
  ${PROJECT_SOURCE_DIR}/capi/include)
target_compile_definitions(intentnav_test_module_shorttable PRIVATE UNIFORM_SHORT_TABLE)
set_target_properties(intentnav_test_module_shorttable PROPERTIES
  PREFIX "lib" OUTPUT_NAME "intentnav-shorttable" SUFFIX ".so.${PROJECT_VERSION_MAJOR}"
  LIBRARY_OUTPUT_DIRECTORY ${INTENTNAV_TEST_MODULE_DIR})
list(APPEND INTENTNAV_TEST_MODULES intentnav_test_module_shorttable)
file(WRITE ${INTENTNAV_TEST_MODULE_DIR}/libintentnav-garbage.so.${PROJECT_VERSION_MAJOR}
  "not an ELF file\n")

add_subdirectory(capi)

# C++ unit tests against the static library (internals visible) and analytic scenes.
find_package(nlohmann_json 3 REQUIRED)
add_executable(intentnav_unit_tests
  map/test_tiled_grid.cpp
  map/test_bev_map.cpp
  map/test_depth_preprocessing.cpp
  map/test_depth_integrator.cpp
  map/test_lidar_integrator.cpp
  frontier/test_frontier_extractor.cpp
  runtime/test_pose_history.cpp
  runtime/test_navigator.cpp
  runtime/test_navigator_loop.cpp
  runtime/test_search_diagnostics.cpp
  runtime/test_target_localisation.cpp
  runtime/test_decision_scheduler.cpp
  runtime/test_decision_loop.cpp
  runtime/test_selection_worker.cpp
  runtime/test_panorama_reprojection.cpp
  config/test_yaml_config.cpp
  config/test_config_hardening.cpp
  planning/test_geodesic_field.cpp
  sim/test_house_generator.cpp
  sim/test_scene_renderer.cpp
  sim/test_agent_episodes.cpp
  sim/test_detector_noise.cpp
  sim/test_episode_runner.cpp
  sim/test_closed_loop.cpp
  sim/test_episode_outcome.cpp
  sim/test_velocity_loop.cpp
  sim/test_intent_labeling.cpp
  sim/test_soak.cpp
  sim/test_episode_metrics.cpp
  sim/test_module_options.cpp
  policy/test_prompt.cpp
  render/test_bev_renderer.cpp
  candidates/test_visual_memory.cpp
  candidates/test_candidate_set.cpp
  policy/test_selector.cpp
  policy/test_selector_module.cpp
  planning/test_grid_planner.cpp
  planning/test_path_follower.cpp
  planning/test_footprint_checker.cpp
  target/test_target_verifier.cpp
  target/test_objectnav_categories.cpp
  target/test_lidar_target_locator.cpp
  platform_adapters/can/test_loopback_transport.cpp
  platform_adapters/can/test_slcan.cpp
  platform_adapters/can/test_socketcan.cpp
  platform_adapters/can/test_agilex_protocol.cpp
  platform_adapters/can/test_wheel_kinematics.cpp
  platform_adapters/can/test_simulated_agilex_base.cpp
  platform_adapters/can/test_agilex_base_driver.cpp
  platform_adapters/can/test_canopen_protocol.cpp
  platform_adapters/can/test_cia402_mecanum_driver.cpp
  platform_adapters/can/test_base_controller.cpp
  platform_adapters/can/test_base_config.cpp
)
target_include_directories(intentnav_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(intentnav_unit_tests PRIVATE intentnav_static intentnav_can intentnav_sim_can intentnav_sim intentnav_sim_tasks
  intentnav_sim_bench
  opencv_core nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(intentnav_unit_tests PRIVATE
  INTENTNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  INTENTNAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  INTENTNAV_TEST_MODULE_DIR="${INTENTNAV_TEST_MODULE_DIR}"
  INTENTNAV_INSTALLED_MODULE_DIR="${INTENTNAV_INSTALLED_MODULE_DIR}")
add_dependencies(intentnav_unit_tests ${INTENTNAV_TEST_MODULES})
if(TARGET intentnav-learned)
  target_compile_definitions(intentnav_unit_tests PRIVATE INTENTNAV_HAVE_LEARNED_MODULE=1)
endif()
include(GoogleTest)
gtest_discover_tests(intentnav_unit_tests DISCOVERY_TIMEOUT 60)

# Reliability harness: fault injection, determinism and concurrent ingest against
# the Navigator, as its own small executable so a ThreadSanitizer build can build just it.
add_executable(intentnav_reliability_tests
  reliability/test_fault_injection.cpp
  reliability/test_determinism.cpp
  reliability/test_concurrent_ingest.cpp
)
target_include_directories(intentnav_reliability_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/capi/include)
target_link_libraries(intentnav_reliability_tests PRIVATE intentnav_static intentnav_sim
  intentnav_sim_bench opencv_core GTest::gtest_main)
gtest_discover_tests(intentnav_reliability_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/reliability/tsan.supp")

# The core's PNG and JPEG codecs against OpenCV's imgcodecs, linked here as the independent
# peer only (the core itself does not link it).
add_executable(intentnav_codec_tests codec/test_codec.cpp)
target_link_libraries(intentnav_codec_tests PRIVATE intentnav_static opencv_imgcodecs
  opencv_imgproc GTest::gtest_main)
gtest_discover_tests(intentnav_codec_tests DISCOVERY_TIMEOUT 60)

add_test(NAME capi_exports_match_header
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:intentnav>
          -DHEADER=${PROJECT_SOURCE_DIR}/capi/include/intentnav/intentnav.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_exports.cmake)
add_test(NAME capi_sim_exports_match_header
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:intentnav_sim_shared>
          -DHEADER=${PROJECT_SOURCE_DIR}/sim/capi/include/intentnav/intentnav_sim.h
          -DMACRO=INTENTNAV_SIM_API -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_exports.cmake)
if(TARGET intentnav_dds_capi)
  # libintentnav-dds likewise exports exactly intentnav_dds.h.
  add_test(NAME capi_dds_exports_match_header
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:intentnav_dds_capi>
            -DHEADER=${PROJECT_SOURCE_DIR}/capi/include/intentnav/intentnav_dds.h
            -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_exports.cmake)
endif()
if(TARGET intentnav_sim_dds_shared)
  # libintentnav-sim-dds (the simulated DDS robots) exports exactly intentnav_sim_dds.h.
  add_test(NAME capi_sim_dds_exports_match_header
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:intentnav_sim_dds_shared>
            -DHEADER=${PROJECT_SOURCE_DIR}/sim/capi/include/intentnav/intentnav_sim_dds.h
            -DMACRO=INTENTNAV_SIM_DDS_API -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_exports.cmake)
  # The adapters' library carries no simulated peer (its symbols are all intentnav_*; this
  # checks the internal names of the robots too).
  add_test(NAME dds_library_has_no_simulated_peer
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:intentnav_dds_capi>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_no_simulated_peer.cmake)
endif()

add_subdirectory(platform_adapters/can)
if(INTENTNAV_WITH_DDS)
  add_subdirectory(platform_adapters/dds)
endif()

# The DDS samples, each a standalone C project built from the INSTALLED SDK by the
# installed_samples fixture (samples_build_against_install: sample dir X's binary is
# tests/installed_samples/build/X/<exe>), each run through one ObjectNav episode in which the
# robot (libintentnav-sim-dds) answers over loopback DDS. Val house 0, episode 1 succeeds
# with each robot (README.md of each sample).
if(INTENTNAV_WITH_DDS AND INTENTNAV_BUILD_SAMPLES AND NOT INTENTNAV_SANITIZE)
  set(_installed_samples ${CMAKE_BINARY_DIR}/tests/installed_samples)
  # One DDS domain each: parallel runs never see each other's robot.
  set(_domain 190)
  foreach(_sample ros2_waypoints quadruped_go2 humanoid_g1)
    add_test(NAME sample_${_sample}_episode
      COMMAND ${_installed_samples}/build/${_sample}/intentnav_${_sample} --house 0 --episode 1
              --max-seconds 120 --domain ${_domain}
              --out ${CMAKE_CURRENT_BINARY_DIR}/sample_out/${_sample})
    math(EXPR _domain "${_domain} + 1")
    set_tests_properties(sample_${_sample}_episode PROPERTIES TIMEOUT 120
      FIXTURES_REQUIRED installed_samples LABELS "sample;dds")
  endforeach()
  # The Python sample: the source bindings over the staging install's libraries.
  set(_stage_lib ${_installed_samples}/staging/${CMAKE_INSTALL_LIBDIR})
  add_test(NAME sample_python_ros2_robot
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/samples/python/ros2_robot.py --house 0
            --episode 1 --domain 193
            --config ${_installed_samples}/staging/share/intentnav/configs/habitat_sim.yaml)
  set_tests_properties(sample_python_ros2_robot PROPERTIES TIMEOUT 120
    FIXTURES_REQUIRED installed_samples LABELS "sample;dds;python"
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/bindings/python;INTENTNAV_LIBRARY=${_stage_lib}/libintentnav.so.1;INTENTNAV_SIM_LIBRARY=${_stage_lib}/libintentnav-sim.so.1;INTENTNAV_DDS_LIBRARY=${_stage_lib}/libintentnav-dds.so.1;INTENTNAV_SIM_DDS_LIBRARY=${_stage_lib}/libintentnav-sim-dds.so.1")
endif()

# The installed SDK, consumed the way vendors do (find_package and pkg-config). A sanitized
# library cannot be linked by an unsanitized consumer, so only plain builds run it.
if(NOT INTENTNAV_SANITIZE)
  add_test(NAME install_and_consume
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_and_consume -DCC=${CMAKE_C_COMPILER}
            -DGENERATOR=${CMAKE_GENERATOR} -DWITH_LEARNED=$<TARGET_EXISTS:intentnav-learned>
            -DWITH_DDS=$<TARGET_EXISTS:intentnav_dds_capi>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consume.cmake)
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 300)
  # The embodiment samples, built from the installed SDK (their installed sources) and run
  # for one ObjectNav episode each: exit 0 only when the episode succeeded.
  if(INTENTNAV_BUILD_SAMPLES)
    set(INSTALLED_SAMPLES ${CMAKE_CURRENT_BINARY_DIR}/installed_samples)
    add_test(NAME samples_build_against_install
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
              -DWORK_DIR=${INSTALLED_SAMPLES} -DCC=${CMAKE_C_COMPILER}
              -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/samples.cmake)
    set_tests_properties(samples_build_against_install PROPERTIES TIMEOUT 300
      FIXTURES_SETUP installed_samples)
    # Val house 100003, episode 1: a plant 2 m away, over each protocol's frames.
    add_test(NAME sample_wheeled_can_agilex_episode
      COMMAND ${INSTALLED_SAMPLES}/build/wheeled_can/intentnav_wheeled_can --protocol agilex
              --out ${INSTALLED_SAMPLES}/out/wheeled_can_agilex)
    add_test(NAME sample_wheeled_can_cia402_episode
      COMMAND ${INSTALLED_SAMPLES}/build/wheeled_can/intentnav_wheeled_can --protocol cia402
              --out ${INSTALLED_SAMPLES}/out/wheeled_can_cia402)
    set_tests_properties(sample_wheeled_can_agilex_episode sample_wheeled_can_cia402_episode
      PROPERTIES FIXTURES_REQUIRED installed_samples LABELS sample TIMEOUT 300)
  endif()
  # The Debian packages: built, inspected, unpacked into a staging root and consumed.
  add_test(NAME debian_packages
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/debian_packages -DCC=${CMAKE_C_COMPILER}
            -DGENERATOR=${CMAKE_GENERATOR} -DVERSION=${PROJECT_VERSION} -DPYTHON3=/usr/bin/python3
            -DWITH_LEARNED=$<TARGET_EXISTS:intentnav-learned>
            -DWITH_DDS=$<TARGET_EXISTS:intentnav_dds_capi>
            -DWITH_VLM=$<TARGET_EXISTS:intentnav-vlm>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/debian_packages.cmake)
  set_tests_properties(debian_packages PROPERTIES TIMEOUT 300)
endif()

# The learned selector (libtorch builds only) against an analytic TorchScript model that
# policy/make_reference_model.py writes into the build tree (the fixture below; nothing
# binary is committed). The bench uses the same model.
if(INTENTNAV_WITH_TORCH)
  set(INTENTNAV_REFERENCE_MODEL_DIR ${CMAKE_CURRENT_BINARY_DIR}/reference_model
      CACHE INTERNAL "the learned selector's analytic test model (ctest fixture)")
  add_test(NAME learned_reference_model
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/policy/make_reference_model.py
            ${INTENTNAV_REFERENCE_MODEL_DIR})
  set_tests_properties(learned_reference_model PROPERTIES FIXTURES_SETUP learned_reference_model)
  add_executable(intentnav_learned_tests policy/test_learned_selector.cpp)
  target_include_directories(intentnav_learned_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(intentnav_learned_tests PRIVATE intentnav_static intentnav_learned_objects intentnav_sim
    opencv_core GTest::gtest_main)
  target_compile_definitions(intentnav_learned_tests PRIVATE
    INTENTNAV_REFERENCE_MODEL_DIR="${INTENTNAV_REFERENCE_MODEL_DIR}")
  gtest_discover_tests(intentnav_learned_tests DISCOVERY_TIMEOUT 60
    PROPERTIES FIXTURES_REQUIRED learned_reference_model)
endif()

# The script that checks a refactor left the closed loop's behaviour unchanged
# (sim/tools/compare_bench_runs.py), on hand-made results.
add_test(NAME compare_bench_runs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim/test_compare_bench_runs.py)
