# The C API test, in C99: it includes only intentnav.h and links only the shared library,
# so it exercises exactly what a C host sees.
add_executable(intentnav_capi_c_test test_capi.c)
target_link_libraries(intentnav_capi_c_test PRIVATE intentnav)
set_target_properties(intentnav_capi_c_test PROPERTIES
  LINKER_LANGUAGE C
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(intentnav_capi_c_test PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME capi_c COMMAND intentnav_capi_c_test)

# The decision loop through the C API (same rules: C99, only intentnav.h, only the .so).
add_executable(intentnav_capi_loop_c_test test_capi_loop.c)
target_link_libraries(intentnav_capi_loop_c_test PRIVATE intentnav)
set_target_properties(intentnav_capi_loop_c_test PROPERTIES
  LINKER_LANGUAGE C
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(intentnav_capi_loop_c_test PRIVATE -Wall -Wextra -Wpedantic -Werror)
if(INTENTNAV_SANITIZE)
  # As for intentnav_capi_c_test: the sanitized library needs the C++ sanitizer runtimes.
  set_target_properties(intentnav_capi_loop_c_test PROPERTIES LINKER_LANGUAGE CXX)
endif()
add_test(NAME capi_loop_c COMMAND intentnav_capi_loop_c_test)

# The CAN base controller through the C API (same rules).
add_executable(intentnav_capi_base_c_test test_capi_base.c)
target_link_libraries(intentnav_capi_base_c_test PRIVATE intentnav m)
set_target_properties(intentnav_capi_base_c_test PROPERTIES
  LINKER_LANGUAGE C
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(intentnav_capi_base_c_test PRIVATE -Wall -Wextra -Wpedantic -Werror
  -Wno-unused-function)
if(INTENTNAV_SANITIZE)
  set_target_properties(intentnav_capi_base_c_test PROPERTIES LINKER_LANGUAGE CXX)
endif()
add_test(NAME capi_base_c COMMAND intentnav_capi_base_c_test)
