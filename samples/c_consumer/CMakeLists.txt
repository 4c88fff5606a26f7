# Built against an installed SDK, not this tree: tests/install/consume.cmake configures this
# folder with CMAKE_PREFIX_PATH=<staging prefix>.
cmake_minimum_required(VERSION 3.25)
project(intentnav_c_consumer LANGUAGES C CXX)
option(USE_STATIC "link IntentNav::intentnav_static instead of the shared library" OFF)
find_package(IntentNav 0.3 REQUIRED)
add_executable(c_consumer main.c)
if(USE_STATIC)
  target_link_libraries(c_consumer PRIVATE IntentNav::intentnav_static)
  set_target_properties(c_consumer PROPERTIES LINKER_LANGUAGE CXX)
else()
  target_link_libraries(c_consumer PRIVATE IntentNav::intentnav)
endif()
