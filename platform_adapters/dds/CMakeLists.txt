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

# The adapters, compiled once (position-independent) for the internal static library and
# for libintentnav-dds. They see the core's headers but link none of it: the static library
# adds intentnav_static, libintentnav-dds its own copies of the few core sources they use.
add_library(intentnav_dds_objects OBJECT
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
  src/dds_config.cpp
)
# The generated C sources compile into the objects (PRIVATE link); the generated headers
# are public so tests can read raw samples with the same type descriptors.
target_include_directories(intentnav_dds_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/sdk/include)
# idlc's generated C uses _Alignof (C11); the project default is C99.
set_target_properties(intentnav_dds_objects PROPERTIES C_STANDARD 11)
target_link_libraries(intentnav_dds_objects
  PUBLIC CycloneDDS::ddsc
  PRIVATE intentnav_dds_idl intentnav_ros2_idl nlohmann_json::nlohmann_json yaml-cpp)

# Internal (tests, the simulator): the adapters over the static core. The simulated robots
# (test doubles) are the simulator's: sim/dds_robots.
add_library(intentnav_dds STATIC $<TARGET_OBJECTS:intentnav_dds_objects>)
target_include_directories(intentnav_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(intentnav_dds
  PUBLIC intentnav_static CycloneDDS::ddsc
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

# libintentnav-dds.so.1: the C API of the adapters (capi/include/intentnav/intentnav_dds.h).
# It links libintentnav (intentnav_navigator_push_pose) and Cyclone DDS; only intentnav_*
# symbols are exported (hidden visibility plus a version script).
set(_sdk ${PROJECT_SOURCE_DIR}/sdk)
add_library(intentnav_dds_capi SHARED
  ${PROJECT_SOURCE_DIR}/capi/src/intentnav_dds_ros2_capi.cpp
  ${PROJECT_SOURCE_DIR}/capi/src/intentnav_dds_unitree_capi.cpp
  $<TARGET_OBJECTS:intentnav_dds_objects>
  ${_sdk}/src/core/status.cpp
  ${_sdk}/src/core/log.cpp
  ${_sdk}/src/config/echo.cpp
  ${_sdk}/src/config/config_file.cpp)
target_include_directories(intentnav_dds_capi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR} ${_sdk}/include)
target_include_directories(intentnav_dds_capi INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/capi/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(intentnav_dds_capi PRIVATE INTENTNAV_BUILDING)
target_link_libraries(intentnav_dds_capi PUBLIC intentnav
  PRIVATE CycloneDDS::ddsc yaml-cpp Threads::Threads)
target_link_options(intentnav_dds_capi PRIVATE
  "-Wl,--version-script=${PROJECT_SOURCE_DIR}/capi/src/intentnav_dds.map")
if(NOT INTENTNAV_SANITIZE)
  target_link_options(intentnav_dds_capi PRIVATE "-Wl,--no-undefined")
endif()
set_target_properties(intentnav_dds_capi PROPERTIES
  OUTPUT_NAME intentnav-dds
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${PROJECT_SOURCE_DIR}/capi/src/intentnav_dds.map
  EXPORT_NAME intentnav_dds)
add_library(IntentNav::intentnav_dds ALIAS intentnav_dds_capi)

# Package libintentnav-dds1 (component dds): the library, its development link and header.
include(GNUInstallDirs)
install(TARGETS intentnav_dds_capi EXPORT IntentNavDdsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dds NAMELINK_COMPONENT dds)
install(FILES ${PROJECT_SOURCE_DIR}/capi/include/intentnav/intentnav_dds.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/intentnav COMPONENT dds)
# find_package(IntentNav) gives IntentNav::intentnav_dds when this package is installed
# (IntentNavConfig.cmake includes the file if it exists).
install(EXPORT IntentNavDdsTargets NAMESPACE IntentNav::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/IntentNav COMPONENT dds)
# pkg-config --cflags --libs intentnav-dds, relocatable like intentnav.pc (the prefix from the
# file's own place).
file(RELATIVE_PATH INTENTNAV_PC_PREFIX_REL /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" INTENTNAV_PC_PREFIX_REL "${INTENTNAV_PC_PREFIX_REL}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/intentnav-dds.pc.in
  ${CMAKE_CURRENT_BINARY_DIR}/intentnav-dds.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/intentnav-dds.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dds)
