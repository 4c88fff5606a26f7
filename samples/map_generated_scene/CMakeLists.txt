find_package(CLI11 REQUIRED)
add_executable(intentnav_map_scene main.cpp)
# Uses only the public C API of the shared library; the sim renders the sensor data.
target_link_libraries(intentnav_map_scene PRIVATE intentnav intentnav_sim opencv_imgcodecs opencv_imgproc CLI11::CLI11)
target_include_directories(intentnav_map_scene PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
