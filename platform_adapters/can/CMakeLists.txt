# CAN transports, protocols (AgileX UGV v2, CANopen CiA 402), kinematics and the base
# controller. The simulated bases and the pty helper are test doubles: they live in the
# simulator (sim/can/, library intentnav_sim_can), never in the shipped libintentnav.
add_library(intentnav_can_objects OBJECT
  src/can_frame.cpp
  src/loopback_transport.cpp
  src/slcan_codec.cpp
  src/slcan_transport.cpp
  src/socketcan_transport.cpp
  src/agilex_protocol.cpp
  src/wheel_kinematics.cpp
  src/base_driver.cpp
  src/agilex_base_driver.cpp
  src/canopen_protocol.cpp
  src/sdo_client.cpp
  src/cia402_mecanum_driver.cpp
  src/cia402_mecanum_setup.cpp
  src/base_controller.cpp
  src/base_config.cpp
)
# Compiled once and linked into libintentnav (shared and static) next to the core, so the
# C API can expose the base controller; intentnav_can is the C++ view of the same code.
target_include_directories(intentnav_can_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/sdk/include)
target_link_libraries(intentnav_can_objects PUBLIC Eigen3::Eigen opencv_core Threads::Threads
  PRIVATE yaml-cpp)
add_library(intentnav_can INTERFACE)
target_include_directories(intentnav_can INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(intentnav_can INTERFACE intentnav_static)
