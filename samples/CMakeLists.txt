add_subdirectory(map_generated_scene)
add_subdirectory(common)
add_subdirectory(wheeled_can)
# The DDS samples (ros2_waypoints, quadruped_go2, humanoid_g1) are standalone C projects
# built against the installed SDK (tests/CMakeLists.txt: sample_*_episode).
