# Python bindings: a pure-ctypes package over the C API (no compiled extension), in
# bindings/python/intentnav. Tests run Debian's python3 (with python3-numpy) against the
# freshly built libintentnav.so; sanitized libraries cannot be dlopen'ed into an
# unsanitized python, hence NOT INTENTNAV_SANITIZE.
find_program(INTENTNAV_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's python3 with python3-numpy
if(BUILD_TESTING AND INTENTNAV_PYTHON3 AND NOT INTENTNAV_SANITIZE)
  # Prints sizeof / offsetof of every public struct; test_layout_and_version.py compares
  # them with the ctypes mirror.
  add_executable(intentnav_py_struct_layout tests/struct_layout.c)
  target_link_libraries(intentnav_py_struct_layout PRIVATE intentnav)
  set_target_properties(intentnav_py_struct_layout PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)

  set(_intentnav_py_env
      "INTENTNAV_LIBRARY=$<TARGET_FILE:intentnav>"
      "INTENTNAV_SIM_LIBRARY=$<TARGET_FILE:intentnav_sim_shared>"
      "INTENTNAV_STRUCT_LAYOUT=$<TARGET_FILE:intentnav_py_struct_layout>"
      "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
      "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET intentnav_dds_capi)
    # intentnav.dds: libintentnav-dds and the C tests' DDS peer (tests/capi).
    list(APPEND _intentnav_py_env "INTENTNAV_DDS_LIBRARY=$<TARGET_FILE:intentnav_dds_capi>"
         "INTENTNAV_CAPI_DDS_PEER=$<TARGET_FILE:intentnav_capi_dds_peer>"
         "INTENTNAV_SIM_DDS_LIBRARY=$<TARGET_FILE:intentnav_sim_dds_shared>")
  endif()
  add_test(NAME python_bindings
           COMMAND ${INTENTNAV_PYTHON3} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(python_bindings PROPERTIES ENVIRONMENT "${_intentnav_py_env}" TIMEOUT 120)

  set(_intentnav_py_sample_out ${CMAKE_CURRENT_BINARY_DIR}/explore_room)
  add_test(NAME python_sample_explore_room
           COMMAND sh -c "rm -f \"$1/bev.png\" && \"$0\" \"$2\" --out \"$1\" --steps 60 && test -s \"$1/bev.png\""
                   ${INTENTNAV_PYTHON3} ${_intentnav_py_sample_out}
                   ${CMAKE_CURRENT_SOURCE_DIR}/../../samples/python/explore_room.py)
  set_tests_properties(python_sample_explore_room PROPERTIES
                       ENVIRONMENT "${_intentnav_py_env}" TIMEOUT 120)
endif()
