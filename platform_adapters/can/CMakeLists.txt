# CAN transports and protocols (issue 5). Sources are added as they land.
add_library(intentnav_can STATIC
  src/can_frame.cpp
)
target_include_directories(intentnav_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(intentnav_can PUBLIC intentnav_static)
