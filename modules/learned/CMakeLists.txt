# The learned selector (libtorch): libintentnav-learned.so.1, package intentnav-learned.
#
# intentnav_learned_objects is the selector itself; the tests and the bench link it beside
# intentnav_static to test LearnedSelector directly. The module adds the C table and its
# own copies of the few core sources it needs (status, input checks, preprocessing, the
# model directory): hidden symbols, so they never meet the core's.
set(_sdk ${PROJECT_SOURCE_DIR}/sdk)
set(_learned_usage
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${_sdk}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/capi/include>)
set(_learned_defs
  INTENTNAV_INSTALLED_MODEL_DIR="${INTENTNAV_INSTALLED_MODEL_DIR}"
  INTENTNAV_SOURCE_MODEL_DIR="${INTENTNAV_SOURCE_MODEL_DIR}")

add_library(intentnav_learned_objects OBJECT src/learned_selector.cpp)
target_include_directories(intentnav_learned_objects PUBLIC ${_learned_usage})
target_link_libraries(intentnav_learned_objects PUBLIC torch Eigen3::Eigen opencv_core
  opencv_imgproc PRIVATE nlohmann_json::nlohmann_json)

add_library(intentnav-learned SHARED
  src/learned_module.cpp
  $<TARGET_OBJECTS:intentnav_learned_objects>
  ${_sdk}/src/core/status.cpp
  ${_sdk}/src/policy/selector_input.cpp
  ${_sdk}/src/policy/learned_inputs.cpp
  ${_sdk}/src/policy/default_model_dir.cpp)
target_include_directories(intentnav-learned PRIVATE ${_learned_usage}
  ${PROJECT_SOURCE_DIR}/modules/common/include)
target_compile_definitions(intentnav-learned PRIVATE ${_learned_defs}
  INTENTNAV_LEARNED_MODULE_VERSION="${PROJECT_VERSION}")
target_link_libraries(intentnav-learned PRIVATE torch Eigen3::Eigen opencv_core opencv_imgproc)
# One exported symbol (the entry point); --no-undefined proves the module is complete.
target_link_options(intentnav-learned PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/learned_module.map")
if(NOT INTENTNAV_SANITIZE)
  target_link_options(intentnav-learned PRIVATE "-Wl,--no-undefined")
endif()
set_target_properties(intentnav-learned PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${INTENTNAV_BUILD_MODULE_DIR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/learned_module.map)

install(TARGETS intentnav-learned
  LIBRARY DESTINATION ${INTENTNAV_MODULE_INSTALL_DIR} COMPONENT learned NAMELINK_SKIP)
if(EXISTS "${INTENTNAV_SOURCE_MODEL_DIR}")
  install(DIRECTORY "${INTENTNAV_SOURCE_MODEL_DIR}/"
          DESTINATION "${CMAKE_INSTALL_DATADIR}/intentnav/models/intentnav_selector"
          COMPONENT learned)
endif()
