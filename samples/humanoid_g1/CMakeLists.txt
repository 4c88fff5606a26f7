add_executable(intentnav_humanoid_g1 main.cpp)
target_link_libraries(intentnav_humanoid_g1 PRIVATE intentnav_samples_dds_common)
# Inflation for the synthetic houses (built for a 0.18 m agent): see README.md.
target_compile_definitions(intentnav_humanoid_g1 PRIVATE
  INTENTNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs" INTENTNAV_G1_SIM_INFLATION=0.0)
if(BUILD_TESTING)
  add_test(NAME sample_humanoid_g1_episode
    COMMAND intentnav_humanoid_g1 --house 100003 --episode 5 --max-seconds 120
            --out ${CMAKE_CURRENT_BINARY_DIR}/test_out)
  set_tests_properties(sample_humanoid_g1_episode PROPERTIES TIMEOUT 120 LABELS "sample;dds")
  # Bring-up mode against a simulated robot in the same process (no sim world).
  add_test(NAME sample_humanoid_g1_bringup_dry_run
    COMMAND intentnav_humanoid_g1 --network-interface lo --simulated-peer --duration 1 --vx 0.2)
  set_tests_properties(sample_humanoid_g1_bringup_dry_run PROPERTIES TIMEOUT 30 LABELS "sample;dds")
endif()
