find_package(CLI11 REQUIRED)
add_executable(intentnav_wheeled_can main.cpp can_base_link.cpp)
target_link_libraries(intentnav_wheeled_can PRIVATE intentnav_can intentnav_sim_bench CLI11::CLI11)
target_compile_definitions(intentnav_wheeled_can PRIVATE
  INTENTNAV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
