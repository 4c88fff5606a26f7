// Reading a configuration file without trusting the path: only a regular file of at most
// kMaxConfigFileBytes is read, so /dev/zero, a FIFO or a multi-gigabyte file is refused
// before a byte is read instead of filling memory (or blocking on a FIFO without writer).
#pragma once

#include <cstddef>
#include <string>

#include "intentnav/core/status.h"

namespace intentnav::config {

constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;  // 1 MiB

// The file's bytes. kIo when it cannot be opened or read; kConfigFileRejected when it is not
// a regular file (directory, FIFO, device, socket) or larger than kMaxConfigFileBytes.
// Messages name the path (escaped, truncated), never the contents.
Status ReadConfigFile(const std::string& path, std::string* text);

}  // namespace intentnav::config
