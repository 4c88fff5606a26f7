# DDS adapter tests: loopback only (interface lo, multicast off, peer 127.0.0.1), one
# domain id per test so parallel ctest processes never see each other's traffic.
add_executable(intentnav_dds_tests
  test_domain_options.cpp
  test_ros2_wire.cpp
  test_ros2_waypoint.cpp
  test_ros2_odometry.cpp
  test_unitree_clients.cpp
  test_motion_streamer.cpp
  test_simulated_unitree_robot.cpp
)
target_link_libraries(intentnav_dds_tests PRIVATE intentnav_dds GTest::gtest_main)
gtest_discover_tests(intentnav_dds_tests DISCOVERY_TIMEOUT 60)
