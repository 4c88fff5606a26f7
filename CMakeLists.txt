cmake_minimum_required(VERSION 3.25)
project(IntentNav VERSION 1.0.0 DESCRIPTION "Embeddable object-navigation SDK" LANGUAGES C CXX)

option(INTENTNAV_WITH_DDS "Build the ROS 2 / Unitree DDS adapters (Cyclone DDS 0.10 from Debian)" ON)
option(INTENTNAV_WITH_TORCH "Build the libtorch learned selector (Debian libtorch-dev)" ON)
set(INTENTNAV_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. 'address,undefined' or 'thread'")
option(INTENTNAV_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(INTENTNAV_BUILD_SAMPLES "Build the samples" ON)
option(INTENTNAV_BUILD_FUZZERS "Build the fuzz targets in fuzz/ (corpus replay ctests unless INTENTNAV_FUZZ_ENGINE=libfuzzer)" ON)
include(CTest)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(INTENTNAV_SANITIZE)
  add_compile_options(-fsanitize=${INTENTNAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${INTENTNAV_SANITIZE})
endif()
if(INTENTNAV_SANITIZE OR INTENTNAV_FUZZ_ENGINE STREQUAL "libfuzzer")
  # No ifunc-dispatched clones (map/depth_integrator.cpp): their resolvers run before the
  # sanitizer runtimes start.
  add_compile_definitions(INTENTNAV_SANITIZED_BUILD=1)
endif()
if(INTENTNAV_BUILD_FUZZERS AND INTENTNAV_FUZZ_ENGINE STREQUAL "libfuzzer")
  # Coverage instrumentation for libFuzzer in every library; fuzz/ links -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The C header is the single source of the version; the project version must agree.
file(STRINGS capi/include/intentnav/intentnav.h _version_lines REGEX "#define INTENTNAV_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _version_lines)
  if(_line MATCHES "INTENTNAV_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)")
    set(_header_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()
if(NOT "${_header_MAJOR}.${_header_MINOR}.${_header_PATCH}" STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "intentnav.h says ${_header_MAJOR}.${_header_MINOR}.${_header_PATCH}, project() says ${PROJECT_VERSION}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# imgcodecs for the simulator, the samples and the codec test's peer only: the core does not
# link it (its 139 libraries stay out of libintentnav.so).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# The core's PNG and JPEG (sdk/src/codec), found here so the core's link interface names
# targets every directory sees.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

if(INTENTNAV_WITH_TORCH)
  # Debian's libtorch-dev (1.13) installs TorchConfig.cmake. QUIET: its own not-found message
  # does not say how to get it.
  find_package(Torch QUIET)
  if(NOT Torch_FOUND)
    message(FATAL_ERROR "INTENTNAV_WITH_TORCH=ON but libtorch was not found (TorchConfig.cmake). "
      "Run packaging/install-deps.sh (Debian libtorch-dev), point CMAKE_PREFIX_PATH at a "
      "libtorch install, or configure with -DINTENTNAV_WITH_TORCH=OFF (no 'learned' selector).")
  endif()
  message(STATUS "IntentNav: learned selector module with libtorch ${Torch_VERSION}")
  find_package(nlohmann_json 3 REQUIRED)  # model.json
endif()
if(INTENTNAV_WITH_DDS)
  find_package(CycloneDDS 0.10 REQUIRED)
endif()

include(GNUInstallDirs)
# Where the shipped model and the selector modules live, installed and in this build tree.
# Modules are built into lib/intentnav/modules, which the build tree's binaries (one folder
# down) find as ../lib/intentnav/modules, as installed ones do (intentnav_selector_module.h).
set(INTENTNAV_INSTALLED_MODEL_DIR
    "${CMAKE_INSTALL_FULL_DATADIR}/intentnav/models/intentnav_selector")
set(INTENTNAV_SOURCE_MODEL_DIR "${PROJECT_SOURCE_DIR}/models/intentnav_selector")
set(INTENTNAV_MODULE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/intentnav/modules")
set(INTENTNAV_INSTALLED_MODULE_DIR "${CMAKE_INSTALL_FULL_LIBDIR}/intentnav/modules")
set(INTENTNAV_BUILD_MODULE_DIR "${PROJECT_BINARY_DIR}/lib/intentnav/modules")

add_subdirectory(sdk)
add_subdirectory(capi)
add_subdirectory(modules)
add_subdirectory(sim)
add_subdirectory(platform_adapters)
if(INTENTNAV_WITH_DDS)
  # The simulated DDS robots need the adapters and the simulator.
  add_subdirectory(sim/dds_robots)
endif()
# The embodiment samples are built against the installed SDK only (samples/CMakeLists.txt,
# ctest samples_build_against_install); map_generated_scene uses the simulator's analytic
# scene and is built here.
if(INTENTNAV_BUILD_SAMPLES)
  add_subdirectory(samples/map_generated_scene)
endif()
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  if(INTENTNAV_SANITIZE AND TARGET intentnav_capi_c_test)
    # The sanitized library needs the C++ parts of the sanitizer runtimes, which clang
    # links only when the executable is linked as C++.
    set_target_properties(intentnav_capi_c_test PROPERTIES LINKER_LANGUAGE CXX)
  endif()
endif()
if(INTENTNAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(INTENTNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

add_subdirectory(bindings/python)
add_subdirectory(training)
if(BUILD_TESTING)
  add_subdirectory(tests/docs)
endif()

# The shipped navigator and base profiles, beside the model: share/intentnav/configs/.
include(GNUInstallDirs)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/intentnav/configs
        COMPONENT runtime FILES_MATCHING PATTERN "*.yaml")

# The samples' sources, to build against this install (IntentNav_SAMPLES_DIR).
install(DIRECTORY samples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/intentnav/samples COMPONENT dev
        PATTERN "map_generated_scene" EXCLUDE PATTERN "__pycache__" EXCLUDE)

# Last, so every install rule above is packaged.
include(packaging/cpack.cmake)
