# Documentation checks: docs/ against the code (standard-library Python, no build needed).
add_test(NAME docs_configuration_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_config_doc.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_capi_guide
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_capi_doc.py ${PROJECT_SOURCE_DIR})
