find_package(CLI11 REQUIRED)
add_executable(intentnav_wheeled_can main.cpp can_base_link.cpp)
target_link_libraries(intentnav_wheeled_can PRIVATE intentnav_can intentnav_sim_can intentnav_samples_common CLI11::CLI11)
target_compile_definitions(intentnav_wheeled_can PRIVATE
  INTENTNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")

if(BUILD_TESTING)
  # Each completes ObjectNav episode 1 of house 100003 (a plant 2 m away) in the synthetic
  # world through the real protocol code; the exit status is 0 only on success.
  add_test(NAME sample_wheeled_can_agilex_slcan_pty
    COMMAND intentnav_wheeled_can --protocol agilex --transport slcan-pty
            --out ${CMAKE_CURRENT_BINARY_DIR}/out-agilex)
  add_test(NAME sample_wheeled_can_cia402_loopback
    COMMAND intentnav_wheeled_can --protocol cia402 --transport loopback
            --out ${CMAKE_CURRENT_BINARY_DIR}/out-cia402)
endif()
