# Documentation checks: docs/ against the code (standard-library Python, no build needed).
add_test(NAME docs_configuration_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_config_doc.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_capi_guide
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_capi_doc.py ${PROJECT_SOURCE_DIR})

# Every marked shell block of the firmware guide, run as written against a staging install
# (run_doc_commands.py; needs the whole build, like install_and_consume, hence not docs_*).
# Point it at README.md too by marking its ```sh blocks and adding it to the list.
if(NOT INTENTNAV_SANITIZE)
  add_test(NAME doc_commands_firmware
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.py
                   --build-dir ${PROJECT_BINARY_DIR} --work-dir ${CMAKE_CURRENT_BINARY_DIR}/doc_commands
                   ${PROJECT_SOURCE_DIR}/docs/embedding-in-firmware.md)
  set_tests_properties(doc_commands_firmware PROPERTIES TIMEOUT 300)
endif()
