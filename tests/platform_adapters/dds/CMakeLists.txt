# DDS adapter tests: loopback only (interface lo, multicast off, peer 127.0.0.1), one
# domain id per test so parallel ctest processes never see each other's traffic.
add_executable(intentnav_dds_tests
  test_domain_options.cpp
  test_ros2_wire.cpp
  test_ros2_waypoint.cpp
  test_ros2_odometry.cpp
  test_unitree_clients.cpp
  test_motion_streamer.cpp
  ${PROJECT_SOURCE_DIR}/tests/sim/dds_robots/test_simulated_unitree_robot.cpp
)
# The Unitree tests talk to the simulator's SimulatedUnitreeRobot (sim/dds_robots).
target_link_libraries(intentnav_dds_tests PRIVATE intentnav_dds intentnav_sim_dds_robots
  GTest::gtest_main)
target_include_directories(intentnav_dds_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(intentnav_dds_tests DISCOVERY_TIMEOUT 60)

# Independent peers: nav_msgs/Odometry compiled by idlc with type information from
# rosidl-style IDL (typedef'd fixed arrays) and from IDL with inline arrays, each in its own
# process (their C type names equal the SDK's).
set(_peer_exes)
foreach(_form rosidl inline)
  if(_form STREQUAL "rosidl")
    set(_idl nav_msgs_odometry)
  else()
    set(_idl nav_msgs_odometry_inline)
  endif()
  idlc_generate(TARGET intentnav_${_form}_peer_idl
    FILES ${CMAKE_CURRENT_SOURCE_DIR}/rosidl_peer/${_idl}.idl)
  add_executable(intentnav_${_form}_odometry_peer rosidl_peer/rosidl_odometry_peer.cpp)
  set_target_properties(intentnav_${_form}_odometry_peer PROPERTIES C_STANDARD 11)
  target_compile_definitions(intentnav_${_form}_odometry_peer PRIVATE
    PEER_TYPES_HEADER="${_idl}.h")
  target_link_libraries(intentnav_${_form}_odometry_peer PRIVATE intentnav_${_form}_peer_idl
    CycloneDDS::ddsc)
  list(APPEND _peer_exes intentnav_${_form}_odometry_peer)
endforeach()
add_executable(intentnav_dds_peer_tests test_rosidl_peer.cpp)
target_link_libraries(intentnav_dds_peer_tests PRIVATE intentnav_dds GTest::gtest_main)
target_compile_definitions(intentnav_dds_peer_tests PRIVATE
  INTENTNAV_ROSIDL_PEER="$<TARGET_FILE:intentnav_rosidl_odometry_peer>"
  INTENTNAV_INLINE_PEER="$<TARGET_FILE:intentnav_inline_odometry_peer>")
add_dependencies(intentnav_dds_peer_tests ${_peer_exes})
gtest_discover_tests(intentnav_dds_peer_tests DISCOVERY_TIMEOUT 60)
