# Platform adapters: CAN (always built: the protocol code needs nothing but the kernel
# headers, and runs over slcan or loopback where the kernel has no CAN support).
add_subdirectory(can)
