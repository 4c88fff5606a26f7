# DDS adapters: ROS 2 wire types and Unitree SDK2 requests over Cyclone DDS 0.10.
# CycloneDDSConfig.cmake (found by the root) brings idlc_generate() from idlc/Generate.cmake.
if(NOT COMMAND idlc_generate)
  include(${CycloneDDS_DIR}/idlc/Generate.cmake)
endif()
find_package(nlohmann_json 3 REQUIRED)

# @final types (idlc's default, made explicit in the IDL) serialise as plain XCDR1,
# which is what rmw_cyclonedds_cpp and the Unitree SDK put on the wire.
idlc_generate(TARGET intentnav_dds_idl
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/unitree_api.idl
  DEFAULT_EXTENSIBILITY final)
# ROS 2 types without XTypes type information: peers then match on the type name, as
# rmw_cyclonedds does, whether their IDL declares fixed arrays inline or through rosidl's
# typedefs (double__36). With type information the two forms get different type ids and
# Cyclone 0.10 refuses the match (TYPE_CONSISTENCY) even with type coercion allowed.
idlc_generate(TARGET intentnav_ros2_idl
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_msgs.idl
  DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)

add_library(intentnav_dds STATIC
  src/domain_options.cpp
  src/participant.cpp
  src/entity.cpp
  src/dds_util.cpp
  src/ros_names.cpp
  src/ros_conversions.cpp
  src/ros2_waypoint_publisher.cpp
  src/ros2_odometry_publisher.cpp
  src/ros2_odometry_subscriber.cpp
  src/unitree_api.cpp
  src/request_client.cpp
  src/go2_sport_client.cpp
  src/g1_loco_client.cpp
  src/motion_streamer.cpp
  src/simulated_unitree_robot.cpp
)
# The generated C sources compile into this library (PRIVATE link); the generated headers
# are public so tests can read raw samples with the same type descriptors.
target_include_directories(intentnav_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR})
# idlc's generated C uses _Alignof (C11); the project default is C99.
set_target_properties(intentnav_dds PROPERTIES C_STANDARD 11)
target_link_libraries(intentnav_dds
  PUBLIC intentnav_static CycloneDDS::ddsc
  PRIVATE intentnav_dds_idl intentnav_ros2_idl nlohmann_json::nlohmann_json Threads::Threads)
