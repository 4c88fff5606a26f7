# The training package (Python, Debian's python3-torch): its unit tests, and a smoke run of
# the whole pipeline (demos -> labels -> training -> export -> closed loop with the learned
# selector). Both need the unsanitized library and, for the closed loop, libtorch.
find_program(INTENTNAV_TRAINING_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BUILD_TESTING AND INTENTNAV_TRAINING_PYTHON3 AND NOT INTENTNAV_SANITIZE)
  add_test(NAME training_python
           COMMAND ${INTENTNAV_TRAINING_PYTHON3} -m unittest discover -s tests -t .
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(training_python PROPERTIES
                       ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
  if(INTENTNAV_WITH_TORCH)
    add_test(NAME training_pipeline_smoke
             COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:intentnav-sim>
                     -DPYTHON3=${INTENTNAV_TRAINING_PYTHON3}
                     -DTRAINING_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/smoke
                     -DCONFIG=${PROJECT_SOURCE_DIR}/configs/habitat_sim.yaml
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_pipeline.cmake)
    set_tests_properties(training_pipeline_smoke PROPERTIES TIMEOUT 600)
  endif()
endif()
