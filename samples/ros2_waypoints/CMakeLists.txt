add_executable(intentnav_ros2_waypoints main.cpp ros2_waypoint_link.cpp point_reader.cpp)
target_link_libraries(intentnav_ros2_waypoints PRIVATE intentnav_samples_dds_common)
# point_reader.cpp reads PointStamped with the adapters' generated type (ros2_msgs.h).
set_target_properties(intentnav_ros2_waypoints PROPERTIES C_STANDARD 11)
target_compile_definitions(intentnav_ros2_waypoints PRIVATE
  INTENTNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
if(BUILD_TESTING)
  add_test(NAME sample_ros2_waypoints_episode
    COMMAND intentnav_ros2_waypoints --house 100003 --episode 1 --max-seconds 120
            --out ${CMAKE_CURRENT_BINARY_DIR}/test_out)
  set_tests_properties(sample_ros2_waypoints_episode PROPERTIES TIMEOUT 120 LABELS "sample;dds")
endif()
