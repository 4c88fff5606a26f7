# Python bindings (ctypes over the C API): being written.
