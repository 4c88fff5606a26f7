# A C99 test of the C API that sees only the installed C headers (intentnav.h, and
# intentnav_sim.h where it links intentnav_sim_shared) and links only the shared libraries.
function(intentnav_add_c_api_test name target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE intentnav ${ARGN})
  set_target_properties(${target} PROPERTIES
    LINKER_LANGUAGE C
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(INTENTNAV_SANITIZE)
    # The sanitized library needs the C++ sanitizer runtimes.
    set_target_properties(${target} PROPERTIES LINKER_LANGUAGE CXX)
  endif()
  add_test(NAME ${name} COMMAND ${target})
endfunction()

# The C API test: exactly what a C host sees.
intentnav_add_c_api_test(capi_c intentnav_capi_c_test test_capi.c)

# The decision loop through the C API (same rules), in four executables sharing the scene
# of capi_loop_scene.h: the loop's contract (ingest, getters before a decision, callbacks),
# a decision and its products, selector plug-ins and latency, and the waypoint follower.
intentnav_add_c_api_test(capi_loop_c intentnav_capi_loop_c_test test_capi_loop.c)
intentnav_add_c_api_test(capi_decision_c intentnav_capi_decision_c_test test_capi_decision.c)
intentnav_add_c_api_test(capi_selector_c intentnav_capi_selector_c_test test_capi_selector.c)
intentnav_add_c_api_test(capi_follower_c intentnav_capi_follower_c_test test_capi_follower.c)
# Selectors by name reach the C99 test modules of tests/policy/test_modules.
set_tests_properties(capi_selector_c PROPERTIES
  ENVIRONMENT "INTENTNAV_MODULE_PATH=${INTENTNAV_TEST_MODULE_DIR}")
add_dependencies(intentnav_capi_selector_c_test ${INTENTNAV_TEST_MODULES})
foreach(_t loop decision selector follower)
  # Not every test uses every helper of the shared scene.
  target_compile_options(intentnav_capi_${_t}_c_test PRIVATE -Wno-unused-function)
endforeach()

# The CAN base controller through the C API (same rules, plus the simulator's header and
# library: the simulated bases are test doubles, reached as transport plug-ins).
intentnav_add_c_api_test(capi_base_c intentnav_capi_base_c_test test_capi_base.c
  intentnav_sim_shared m)
target_compile_options(intentnav_capi_base_c_test PRIVATE -Wno-unused-function)

# An ObjectNav episode through intentnav.h and intentnav_sim.h alone: known actions integrate
# exactly, and the nearest baseline solves a short episode, scored by the simulator.
intentnav_add_c_api_test(capi_sim_c intentnav_capi_sim_c_test test_capi_sim.c
  intentnav_sim_shared m)
target_compile_definitions(intentnav_capi_sim_c_test PRIVATE
  INTENTNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
target_compile_options(intentnav_capi_sim_c_test PRIVATE -Wno-unused-function)
set_tests_properties(capi_sim_c PROPERTIES TIMEOUT 300)

# Hostile and careless input (same rules; forks for the cases that used to crash).
intentnav_add_c_api_test(capi_hostile_c intentnav_capi_hostile_c_test test_capi_hostile.c)

# The output-buffer convention of the C API's sources on its own (C++: the helper is
# private to capi/src, so this test sees the sources' headers, not only intentnav.h).
add_executable(intentnav_capi_output_buffer_test test_output_buffer.cpp)
target_include_directories(intentnav_capi_output_buffer_test PRIVATE
  ${PROJECT_SOURCE_DIR}/capi/src)
target_link_libraries(intentnav_capi_output_buffer_test PRIVATE intentnav_static opencv_core
  GTest::gtest_main)
add_test(NAME capi_output_buffer COMMAND intentnav_capi_output_buffer_test)

# The DDS adapters through their C API (libintentnav-dds; same rules), against peers in
# their own processes over loopback: dds/capi_dds_peer (raw ROS 2 readers that print the
# serialized samples, the simulated Unitree robot that prints its requests) and the
# rosidl-style odometry publisher of tests/platform_adapters/dds.
if(TARGET intentnav_dds_capi)
  add_executable(intentnav_capi_dds_peer dds/capi_dds_peer.cpp)
  target_include_directories(intentnav_capi_dds_peer PRIVATE
    ${PROJECT_SOURCE_DIR}/tests/platform_adapters/dds)
  target_link_libraries(intentnav_capi_dds_peer PRIVATE intentnav_dds intentnav_sim_dds_robots)
  foreach(_t ros2 unitree)
    intentnav_add_c_api_test(capi_dds_${_t}_c intentnav_capi_dds_${_t}_c_test
      test_capi_dds_${_t}.c intentnav_dds_capi m)
    target_compile_options(intentnav_capi_dds_${_t}_c_test PRIVATE -Wno-unused-function)
    target_compile_definitions(intentnav_capi_dds_${_t}_c_test PRIVATE
      INTENTNAV_CAPI_DDS_PEER="$<TARGET_FILE:intentnav_capi_dds_peer>"
      INTENTNAV_ROSIDL_PEER="$<TARGET_FILE:intentnav_rosidl_odometry_peer>")
    add_dependencies(intentnav_capi_dds_${_t}_c_test intentnav_capi_dds_peer
      intentnav_rosidl_odometry_peer)
    set_tests_properties(capi_dds_${_t}_c PROPERTIES TIMEOUT 60)
  endforeach()
endif()
# The simulated DDS robots (libintentnav-sim-dds) against libintentnav-dds's objects.
if(TARGET intentnav_sim_dds_shared)
  intentnav_add_c_api_test(capi_sim_dds_c intentnav_capi_sim_dds_c_test test_capi_sim_dds.c
    intentnav_sim_dds_shared intentnav_sim_shared intentnav_dds_capi m)
  target_compile_options(intentnav_capi_sim_dds_c_test PRIVATE -Wno-unused-function)
  set_tests_properties(capi_sim_dds_c PROPERTIES TIMEOUT 60)
endif()
