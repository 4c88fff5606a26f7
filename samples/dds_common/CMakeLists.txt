# Code shared by the DDS samples (quadruped_go2, humanoid_g1, ros2_waypoints).
find_package(CLI11 REQUIRED)
add_library(intentnav_samples_dds_common STATIC
  dds_support.cpp
  unitree_link.cpp
  unitree_sample.cpp)
target_include_directories(intentnav_samples_dds_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(intentnav_samples_dds_common PUBLIC intentnav_dds intentnav_samples_common
  CLI11::CLI11)
