# CAN transports and protocols (issue 5). Sources are added as they land.
add_library(intentnav_can STATIC
  src/can_frame.cpp
  src/loopback_transport.cpp
  src/slcan_codec.cpp
  src/slcan_transport.cpp
  src/socketcan_transport.cpp
  src/agilex_protocol.cpp
  src/wheel_kinematics.cpp
  src/simulated_agilex_base.cpp
)
target_include_directories(intentnav_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(intentnav_can PUBLIC intentnav_static)
