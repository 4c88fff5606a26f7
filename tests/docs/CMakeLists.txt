# Documentation checks: docs/ against the code, the README's length, links and C example
# (standard-library Python).
add_test(NAME docs_configuration_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_config_doc.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_capi_guide
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_capi_doc.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_links
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_links_self_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py --self-test)
# The README's minimal C program compiles against the header and runs (needs the library; not
# in sanitizer builds, whose library needs the sanitizer runtimes linked first).
if(NOT INTENTNAV_SANITIZE)
  add_test(NAME docs_readme_c_example
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_c_example.py
                   ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER} $<TARGET_FILE:intentnav>
                   ${CMAKE_CURRENT_BINARY_DIR}/readme_c_example)
  # Every marked shell block of the firmware guide and the README, run as written against a
  # staging install (run_doc_commands.py; needs the whole build, like install_and_consume).
  add_test(NAME doc_commands_firmware
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.py
                   --build-dir ${PROJECT_BINARY_DIR} --work-dir ${CMAKE_CURRENT_BINARY_DIR}/doc_commands
                   ${PROJECT_SOURCE_DIR}/docs/embedding-in-firmware.md ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(doc_commands_firmware PROPERTIES TIMEOUT 300)
endif()
