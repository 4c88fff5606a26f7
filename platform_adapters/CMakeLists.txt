# Platform adapters: CAN (always built: the protocol code needs nothing but the kernel
# headers, and runs over slcan or loopback where the kernel has no CAN support).
add_subdirectory(can)
# DDS: ROS 2 wire types and Unitree SDK2 requests over Cyclone DDS (INTENTNAV_WITH_DDS).
if(INTENTNAV_WITH_DDS)
  add_subdirectory(dds)
endif()
