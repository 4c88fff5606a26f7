# Built against an installed SDK, not this tree: tests/install/consume.cmake configures this
# folder with CMAKE_PREFIX_PATH=<staging prefix>.
cmake_minimum_required(VERSION 3.25)
project(intentnav_c_consumer LANGUAGES C CXX)
option(USE_STATIC "link IntentNav::intentnav_static instead of the shared library" OFF)
# The simulator's C API (libintentnav-sim, package libintentnav-sim-dev) provides the
# simulated CAN base; it is a shared library either way.
find_package(IntentNav 1.0 REQUIRED COMPONENTS sim)
add_executable(c_consumer main.c)
target_compile_definitions(c_consumer PRIVATE INTENTNAV_CONSUMER_WITH_SIM)
if(USE_STATIC)
  target_link_libraries(c_consumer PRIVATE IntentNav::intentnav_static IntentNav::intentnav_sim)
  set_target_properties(c_consumer PROPERTIES LINKER_LANGUAGE CXX)
else()
  target_link_libraries(c_consumer PRIVATE IntentNav::intentnav IntentNav::intentnav_sim)
endif()
