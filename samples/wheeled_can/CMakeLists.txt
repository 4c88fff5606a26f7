# A vendor's copy builds on its own: cmake -S . -B build -DCMAKE_PREFIX_PATH=<SDK prefix>
cmake_minimum_required(VERSION 3.16)
project(intentnav_wheeled_can C)
if(NOT TARGET IntentNav::intentnav)
  find_package(IntentNav 1.0 REQUIRED COMPONENTS sim)
endif()
add_executable(intentnav_wheeled_can main.c)
set_target_properties(intentnav_wheeled_can PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(intentnav_wheeled_can PRIVATE IntentNav::intentnav IntentNav::intentnav_sim m)
# The shipped navigator and base profiles of the installed SDK (share/intentnav/configs).
target_compile_definitions(intentnav_wheeled_can PRIVATE
  INTENTNAV_SAMPLE_CONFIG_DIR="${IntentNav_CONFIG_DIR}")
