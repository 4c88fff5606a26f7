# dds_robots/: the simulated robots on the far side of the DDS adapters (INTENTNAV_WITH_DDS).
#   intentnav_sim_dds_robots  (static, internal C++): SimulatedUnitreeRobot (the Unitree
#                             request server), the /way_point reader and the ROS 2 robot's
#                             local planner; the DDS tests and the fuzzer link it.
#   libintentnav-sim-dds.so   their C API (capi/include/intentnav/intentnav_sim_dds.h): robots
#                             that move an intentnav_sim_episode's agent.
# Test doubles: never in libintentnav-dds.
find_package(nlohmann_json 3 REQUIRED)
add_library(intentnav_sim_dds_robots STATIC
  src/simulated_unitree_robot.cpp
  src/point_reader.cpp
  src/local_planner.cpp
)
target_include_directories(intentnav_sim_dds_robots PUBLIC ${PROJECT_SOURCE_DIR}/sim/include
  PRIVATE ${PROJECT_SOURCE_DIR}/platform_adapters/dds/src)
target_link_libraries(intentnav_sim_dds_robots PUBLIC intentnav_dds intentnav_sim_tasks
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

# libintentnav-sim-dds.so.MAJOR: links the internal adapters and simulator statically
# (hidden, like libintentnav-sim) and libintentnav-sim for the episode (intentnav_sim.h
# only); exports only intentnav_sim_dds.h's functions.
add_library(intentnav_sim_dds_shared SHARED
  capi/sim_dds_errors_capi.cpp
  capi/sim_ros2_robot_capi.cpp
  capi/sim_unitree_robot_capi.cpp
)
target_include_directories(intentnav_sim_dds_shared PRIVATE ${PROJECT_SOURCE_DIR}/capi/src)
target_include_directories(intentnav_sim_dds_shared PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sim/capi/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/capi/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(intentnav_sim_dds_shared PUBLIC intentnav_sim_shared
  PRIVATE intentnav_sim_dds_robots intentnav_sim_bench)
target_link_options(intentnav_sim_dds_shared PRIVATE -Wl,--as-needed
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/intentnav_sim_dds.map")
if(NOT INTENTNAV_SANITIZE)
  target_link_options(intentnav_sim_dds_shared PRIVATE "-Wl,--no-undefined")
endif()
set_target_properties(intentnav_sim_dds_shared PROPERTIES
  OUTPUT_NAME intentnav-sim-dds
  EXPORT_NAME intentnav_sim_dds
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/intentnav_sim_dds.map)
add_library(IntentNav::intentnav_sim_dds ALIAS intentnav_sim_dds_shared)

# Package libintentnav-sim-dds1 (component simdds): the library, its development link,
# header, CMake targets (IntentNav::intentnav_sim_dds, find_package(IntentNav COMPONENTS
# sim_dds)) and intentnav-sim-dds.pc.
include(GNUInstallDirs)
install(TARGETS intentnav_sim_dds_shared EXPORT IntentNavSimDdsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT simdds NAMELINK_COMPONENT simdds)
install(FILES ${PROJECT_SOURCE_DIR}/sim/capi/include/intentnav/intentnav_sim_dds.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/intentnav COMPONENT simdds)
install(EXPORT IntentNavSimDdsTargets NAMESPACE IntentNav::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/IntentNav COMPONENT simdds)
file(RELATIVE_PATH INTENTNAV_PC_PREFIX_REL /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" INTENTNAV_PC_PREFIX_REL "${INTENTNAV_PC_PREFIX_REL}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/intentnav-sim-dds.pc.in
  ${CMAKE_CURRENT_BINARY_DIR}/intentnav-sim-dds.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/intentnav-sim-dds.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT simdds)
