# libintentnav: the C API over the core. Only intentnav_* symbols are exported (hidden
# visibility plus a version script as a second fence).
# The CAN adapters (platform_adapters/can) are part of the library: their objects are linked
# in like the core's, and the base controller has its own C API section.

# The C API sources, one per object (capi_internal.h holds what they share), compiled once
# (position-independent, like the core) for both libraries.
add_library(intentnav_capi_objects OBJECT
  src/intentnav_errors_capi.cpp          # status names, last error, logging, version
  src/intentnav_navigator_capi.cpp       # create, create_from_file, destroy
  src/intentnav_ingest_capi.cpp          # push_pose / depth / lidar / rgb / detections
  src/intentnav_decision_loop_capi.cpp   # goal, reset, update, wait, request, waypoint events
  src/intentnav_map_capi.cpp             # windows, layers, frontiers, map stats, paths
  src/intentnav_decision_record_capi.cpp # last decision, candidates and their images, prompt
  src/intentnav_bev_capi.cpp             # BEV render and PNG
  src/intentnav_diagnostics_capi.cpp     # selector stats, latency
  src/intentnav_selector_capi.cpp        # the C selector plug-in, selector modules by name
  src/intentnav_follower_capi.cpp        # the waypoint follower
  src/intentnav_base_capi.cpp            # the CAN base controller
  src/input_extent.cpp src/output_buffer.cpp)
target_include_directories(intentnav_capi_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(intentnav_capi_objects PRIVATE INTENTNAV_BUILDING)
target_link_libraries(intentnav_capi_objects PRIVATE intentnav_core intentnav_can_objects yaml-cpp)

add_library(intentnav SHARED $<TARGET_OBJECTS:intentnav_capi_objects>
  $<TARGET_OBJECTS:intentnav_core> $<TARGET_OBJECTS:intentnav_can_objects>)
add_library(intentnav_static STATIC $<TARGET_OBJECTS:intentnav_capi_objects>
  $<TARGET_OBJECTS:intentnav_core> $<TARGET_OBJECTS:intentnav_can_objects>)
include(GNUInstallDirs)
foreach(_t intentnav intentnav_static)
  target_include_directories(${_t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/platform_adapters/can/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
target_link_libraries(intentnav PRIVATE intentnav_core yaml-cpp)
# In the build tree C++ code (tests, samples) links the static library and sees the core's
# headers and dependencies; installed, it is a C library whose static link needs the
# core's dependencies (IntentNavConfig.cmake finds them).
target_link_libraries(intentnav_static PUBLIC $<BUILD_INTERFACE:intentnav_core>
  INTERFACE $<INSTALL_INTERFACE:opencv_imgproc> $<INSTALL_INTERFACE:opencv_core>
  $<INSTALL_INTERFACE:PNG::PNG> $<INSTALL_INTERFACE:JPEG::JPEG> $<INSTALL_INTERFACE:yaml-cpp>
  $<INSTALL_INTERFACE:fcl> $<INSTALL_INTERFACE:Threads::Threads>)
target_link_options(intentnav PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/intentnav.map")
if(NOT INTENTNAV_SANITIZE)
  # Sanitizer runtimes are linked into executables only, so this check needs a plain build.
  target_link_options(intentnav PRIVATE "-Wl,--no-undefined")
endif()
set_target_properties(intentnav PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/intentnav.map)
set_target_properties(intentnav_static PROPERTIES OUTPUT_NAME intentnav)
add_library(IntentNav::intentnav ALIAS intentnav)
add_library(IntentNav::intentnav_static ALIAS intentnav_static)

# ---- install: the C API only (headers, shared + static library, CMake package, pkg-config)
include(CMakePackageConfigHelpers)
set_target_properties(intentnav_static PROPERTIES EXPORT_NAME intentnav_static)
install(TARGETS intentnav EXPORT IntentNavTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev)
install(TARGETS intentnav_static EXPORT IntentNavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(FILES include/intentnav/intentnav.h include/intentnav/intentnav_export.h
  include/intentnav/intentnav_selector_module.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/intentnav COMPONENT dev)
set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/IntentNav)
install(EXPORT IntentNavTargets NAMESPACE IntentNav:: DESTINATION ${_cmake_dir} COMPONENT dev)
set(INTENTNAV_INSTALL_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/intentnav/configs)
set(INTENTNAV_INSTALL_SAMPLES_DIR ${CMAKE_INSTALL_DATADIR}/intentnav/samples)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/IntentNavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/IntentNavConfig.cmake INSTALL_DESTINATION ${_cmake_dir}
  PATH_VARS INTENTNAV_INSTALL_CONFIG_DIR INTENTNAV_INSTALL_SAMPLES_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/IntentNavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/IntentNavConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/IntentNavConfigVersion.cmake
  DESTINATION ${_cmake_dir} COMPONENT dev)
file(RELATIVE_PATH INTENTNAV_PC_PREFIX_REL /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" INTENTNAV_PC_PREFIX_REL "${INTENTNAV_PC_PREFIX_REL}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/intentnav.pc.in ${CMAKE_CURRENT_BINARY_DIR}/intentnav.pc
  @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/intentnav.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
