# The VLM selector (libcurl): libintentnav-vlm.so.MAJOR, package intentnav-vlm.
#
# intentnav_vlm_objects is the selector itself; the tests and the fuzzer link it beside
# intentnav_static to test its parts directly. The module adds the C table and its own copies
# of the few core sources it needs (status, log, echo, the PNG and JPEG codecs): hidden
# symbols, so they never meet the core's. Only this module links libcurl, never the core.
find_package(CURL REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(_sdk ${PROJECT_SOURCE_DIR}/sdk)
set(_vlm_usage
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${_sdk}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/capi/include>)

add_library(intentnav_vlm_objects OBJECT
  src/vlm_options.cpp
  src/candidate_labels.cpp
  src/image_data_url.cpp
  src/chat_request.cpp
  src/chat_response.cpp
  src/http_client.cpp
  src/circuit_breaker.cpp
  src/image_url_cache.cpp
  src/vlm_selector.cpp)
set_target_properties(intentnav_vlm_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(intentnav_vlm_objects PUBLIC ${_vlm_usage})
target_link_libraries(intentnav_vlm_objects PUBLIC opencv_core opencv_imgproc yaml-cpp
  CURL::libcurl PRIVATE nlohmann_json::nlohmann_json)

add_library(intentnav-vlm SHARED
  src/vlm_module.cpp
  $<TARGET_OBJECTS:intentnav_vlm_objects>
  ${_sdk}/src/core/status.cpp
  ${_sdk}/src/core/log.cpp
  ${_sdk}/src/config/echo.cpp
  ${_sdk}/src/codec/png_codec.cpp
  ${_sdk}/src/codec/jpeg_codec.cpp)
target_include_directories(intentnav-vlm PRIVATE ${_vlm_usage}
  ${PROJECT_SOURCE_DIR}/modules/common/include)
target_compile_definitions(intentnav-vlm PRIVATE INTENTNAV_VLM_MODULE_VERSION="${PROJECT_VERSION}")
target_link_libraries(intentnav-vlm PRIVATE opencv_core opencv_imgproc yaml-cpp CURL::libcurl
  PNG::PNG JPEG::JPEG)
# One exported symbol (the entry point); --no-undefined proves the module is complete.
target_link_options(intentnav-vlm PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/vlm_module.map")
if(NOT INTENTNAV_SANITIZE)
  target_link_options(intentnav-vlm PRIVATE "-Wl,--no-undefined")
endif()
set_target_properties(intentnav-vlm PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${INTENTNAV_BUILD_MODULE_DIR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/vlm_module.map)

install(TARGETS intentnav-vlm
  LIBRARY DESTINATION ${INTENTNAV_MODULE_INSTALL_DIR} COMPONENT vlm NAMELINK_SKIP)

# Its tests: the parts against analytic values and golden files, and the whole selector
# against real server processes on 127.0.0.1 (intentnav-serve and a misbehaving server).
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_executable(intentnav_vlm_tests
    tests/test_vlm_options.cpp
    tests/test_chat_request.cpp
    tests/test_chat_response.cpp
    tests/test_circuit_breaker.cpp
    tests/test_image_url_cache.cpp
    tests/test_vlm_servers.cpp
    tests/test_vlm_module.cpp
    tests/test_vlm_navigator.cpp)
  target_include_directories(intentnav_vlm_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(intentnav_vlm_tests PRIVATE intentnav_vlm_objects intentnav_static
    intentnav_sim nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(intentnav_vlm_tests PRIVATE
    INTENTNAV_VLM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests"
    INTENTNAV_VLM_TEST_PYTHON3="/usr/bin/python3"
    INTENTNAV_VLM_TEST_TRAINING_DIR="${PROJECT_SOURCE_DIR}/training"
    INTENTNAV_VLM_TEST_MODEL_DIR="${INTENTNAV_SOURCE_MODEL_DIR}"
    INTENTNAV_VLM_TEST_MODULE_DIR="${INTENTNAV_BUILD_MODULE_DIR}")
  include(GoogleTest)
  add_dependencies(intentnav_vlm_tests intentnav-vlm)
  gtest_discover_tests(intentnav_vlm_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
# The closed loop with --selector vlm against intentnav-serve beside --selector learned on the
# same 50 val episodes (memory frames as PNG), compared episode by episode: every one must
# behave identically (libtorch builds; about 130 s).
if(BUILD_TESTING AND TARGET intentnav-learned AND NOT INTENTNAV_SANITIZE)
  add_test(NAME vlm_closed_loop_vs_learned
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/closed_loop_vs_learned.py
            $<TARGET_FILE:intentnav-sim> ${PROJECT_SOURCE_DIR}/training
            ${INTENTNAV_SOURCE_MODEL_DIR} ${CMAKE_CURRENT_BINARY_DIR}/closed_loop_vs_learned 10)
  set_tests_properties(vlm_closed_loop_vs_learned PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
