# Synthetic worlds: for now the analytic box scene used by tests and the mapping sample.
add_library(intentnav_sim STATIC src/box_scene.cpp)
target_include_directories(intentnav_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The sim shares the core's vocabulary types (poses, intrinsics) but not its internals.
target_include_directories(intentnav_sim PUBLIC ${PROJECT_SOURCE_DIR}/sdk/include)
target_link_libraries(intentnav_sim PUBLIC Eigen3::Eigen)
