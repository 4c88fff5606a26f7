# libintentnav: the C API over the core. Only intentnav_* symbols are exported (hidden
# visibility plus a version script as a second fence).
# The CAN adapters (platform_adapters/can) are part of the library: their objects are linked
# in like the core's, and the base controller has its own C API section.
set(_capi_sources src/intentnav_capi.cpp src/intentnav_base_capi.cpp)

add_library(intentnav SHARED ${_capi_sources} $<TARGET_OBJECTS:intentnav_core>
  $<TARGET_OBJECTS:intentnav_can_objects>)
add_library(intentnav_static STATIC ${_capi_sources} $<TARGET_OBJECTS:intentnav_core>
  $<TARGET_OBJECTS:intentnav_can_objects>)
foreach(_t intentnav intentnav_static)
  target_include_directories(${_t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/platform_adapters/can/include>)
  target_compile_definitions(${_t} PRIVATE INTENTNAV_BUILDING)
endforeach()
target_link_libraries(intentnav PRIVATE intentnav_core yaml-cpp)
target_link_libraries(intentnav_static PUBLIC intentnav_core)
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
