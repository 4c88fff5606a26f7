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
target_link_libraries(intentnav_unit_tests PRIVATE intentnav_static intentnav_can intentnav_sim intentnav_sim_tasks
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

add_subdirectory(platform_adapters/can)
if(INTENTNAV_WITH_DDS)
  add_subdirectory(platform_adapters/dds)
endif()

# The installed SDK, consumed the way vendors do (find_package and pkg-config). A sanitized
# library cannot be linked by an unsanitized consumer, so only plain builds run it.
if(NOT INTENTNAV_SANITIZE)
  add_test(NAME install_and_consume
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_and_consume -DCC=${CMAKE_C_COMPILER}
            -DGENERATOR=${CMAKE_GENERATOR} -DWITH_LEARNED=$<TARGET_EXISTS:intentnav-learned>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consume.cmake)
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 300)
  # The Debian packages: built, inspected, unpacked into a staging root and consumed.
  add_test(NAME debian_packages
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/debian_packages -DCC=${CMAKE_C_COMPILER}
            -DGENERATOR=${CMAKE_GENERATOR} -DVERSION=${PROJECT_VERSION} -DPYTHON3=/usr/bin/python3
            -DWITH_LEARNED=$<TARGET_EXISTS:intentnav-learned>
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
