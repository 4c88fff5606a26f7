# Code shared by every embodiment sample: config loading, the episode loop, map pictures.
add_library(intentnav_samples_common STATIC sample_support.cpp)
target_include_directories(intentnav_samples_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(intentnav_samples_common PUBLIC intentnav_sim_bench)
