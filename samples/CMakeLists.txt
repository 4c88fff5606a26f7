# The embodiment samples, built against an installed SDK the way a vendor builds firmware
# (the SDK installs this folder to <prefix>/share/intentnav/samples):
#   cmake -S <prefix>/share/intentnav/samples -B build-samples -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-samples
# Each sample folder is also a project of its own, to copy out and build alone. CI builds
# this folder from a staging install (ctest samples_build_against_install).
cmake_minimum_required(VERSION 3.16)
project(intentnav_samples C)
find_package(IntentNav 1.0 REQUIRED COMPONENTS sim)
add_subdirectory(c_consumer)
add_subdirectory(wheeled_can)
# The ROS 2 and Unitree samples, where the SDK was built with Cyclone DDS (libintentnav-dds and
# the simulated robots of libintentnav-sim-dds installed).
find_package(IntentNav 1.0 QUIET COMPONENTS dds sim_dds)
if(TARGET IntentNav::intentnav_dds AND TARGET IntentNav::intentnav_sim_dds)
  add_subdirectory(ros2_waypoints)
  add_subdirectory(quadruped_go2)
  add_subdirectory(humanoid_g1)
endif()
