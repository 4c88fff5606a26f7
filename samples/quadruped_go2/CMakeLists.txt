# quadruped_go2: a standalone project built against an installed IntentNav SDK (with ../common_c):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<SDK prefix> && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(intentnav_quadruped_go2 C)
find_package(IntentNav 1.0 REQUIRED COMPONENTS sim dds sim_dds)
add_executable(intentnav_quadruped_go2 main.c ../common_c/sample_common.c ../common_c/unitree_loop.c)
target_include_directories(intentnav_quadruped_go2 PRIVATE ../common_c)
set_target_properties(intentnav_quadruped_go2 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(intentnav_quadruped_go2 PRIVATE IntentNav::intentnav IntentNav::intentnav_dds
  IntentNav::intentnav_sim IntentNav::intentnav_sim_dds m)
# The installed configurations (share/intentnav/configs); --config overrides.
if(DEFINED IntentNav_CONFIG_DIR)
  target_compile_definitions(intentnav_quadruped_go2 PRIVATE INTENTNAV_CONFIG_DIR="${IntentNav_CONFIG_DIR}")
endif()
