# Fuzz targets. Two build modes from one list of targets:
#  - clang with INTENTNAV_FUZZ_ENGINE=libfuzzer: real libFuzzer binaries (-fsanitize=fuzzer;
#    the root adds -fsanitize=fuzzer-no-link to every library for coverage). Run them with
#    fuzz/run_fuzzers.sh BUILD_DIR SECONDS.
#  - anything else (gcc, normal builds): each target links replay_main.cpp, and a ctest
#    fuzz_<name>_corpus replays fuzz/corpus/<name>/ and fuzz/regressions/<name>/, so every
#    committed seed and crash regression runs in every build (ASan+UBSan included).
set(INTENTNAV_FUZZ_ENGINE "" CACHE STRING "Fuzzing engine: 'libfuzzer' (clang only) or empty (corpus replay)")

set(_fuzz_libfuzzer OFF)
if(INTENTNAV_FUZZ_ENGINE STREQUAL "libfuzzer")
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "INTENTNAV_FUZZ_ENGINE=libfuzzer needs clang (CMAKE_CXX_COMPILER_ID is ${CMAKE_CXX_COMPILER_ID})")
  endif()
  set(_fuzz_libfuzzer ON)
elseif(INTENTNAV_FUZZ_ENGINE)
  message(FATAL_ERROR "INTENTNAV_FUZZ_ENGINE must be 'libfuzzer' or empty, not '${INTENTNAV_FUZZ_ENGINE}'")
endif()

add_custom_target(intentnav_fuzzers)
set(INTENTNAV_FUZZ_TARGETS "" CACHE INTERNAL "")

function(intentnav_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  set(_t fuzz_${name})
  if(_fuzz_libfuzzer)
    add_executable(${_t} fuzz_${name}.cpp)
    target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${_t} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_link_libraries(${_t} PRIVATE ${F_LIBS})
  target_include_directories(${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # The sanitized library needs the C++ sanitizer runtimes (see the root CMakeLists).
  set_target_properties(${_t} PROPERTIES LINKER_LANGUAGE CXX)
  add_dependencies(intentnav_fuzzers ${_t})
  set(INTENTNAV_FUZZ_TARGETS ${INTENTNAV_FUZZ_TARGETS} ${_t} CACHE INTERNAL "")
  if(BUILD_TESTING)
    set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND _dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    if(_fuzz_libfuzzer)
      # -runs=0: execute the given inputs once, no mutation, nothing written.
      add_test(NAME ${_t}_corpus COMMAND ${_t} -runs=0 ${_dirs})
    else()
      add_test(NAME ${_t}_corpus COMMAND ${_t} ${_dirs})
    endif()
    set_tests_properties(${_t}_corpus PROPERTIES LABELS fuzz TIMEOUT 300
      ENVIRONMENT "INTENTNAV_FUZZ_QUIET=1")
  endif()
endfunction()

intentnav_add_fuzzer(capi_ingest LIBS intentnav_static)
intentnav_add_fuzzer(capi_config LIBS intentnav_static intentnav_sim_shared)
intentnav_add_fuzzer(slcan LIBS intentnav_can)
intentnav_add_fuzzer(agilex_decode LIBS intentnav_can)
intentnav_add_fuzzer(canopen_decode LIBS intentnav_can)
intentnav_add_fuzzer(reference_replay LIBS intentnav_sim_tasks)
if(TARGET intentnav_vlm_objects)
  intentnav_add_fuzzer(vlm_response LIBS intentnav_vlm_objects intentnav_static)
endif()
if(INTENTNAV_WITH_DDS)
  intentnav_add_fuzzer(dds_decode LIBS intentnav_dds intentnav_sim_dds_robots)
endif()
