# A C99 test of the C API that sees only intentnav.h and links only the shared library.
function(intentnav_add_c_api_test name target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE intentnav ${ARGN})
  set_target_properties(${target} PROPERTIES
    LINKER_LANGUAGE C
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(INTENTNAV_SANITIZE)
    # The sanitized library needs the C++ sanitizer runtimes.
    set_target_properties(${target} PROPERTIES LINKER_LANGUAGE CXX)
  endif()
  add_test(NAME ${name} COMMAND ${target})
endfunction()

# The C API test: exactly what a C host sees.
intentnav_add_c_api_test(capi_c intentnav_capi_c_test test_capi.c)

# The decision loop through the C API (same rules).
intentnav_add_c_api_test(capi_loop_c intentnav_capi_loop_c_test test_capi_loop.c)

# The CAN base controller through the C API (same rules).
intentnav_add_c_api_test(capi_base_c intentnav_capi_base_c_test test_capi_base.c m)
target_compile_options(intentnav_capi_base_c_test PRIVATE -Wno-unused-function)

# Hostile and careless input (same rules; forks for the cases that used to crash).
intentnav_add_c_api_test(capi_hostile_c intentnav_capi_hostile_c_test test_capi_hostile.c)
