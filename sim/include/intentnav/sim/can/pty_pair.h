// A pseudo-terminal pair in raw mode, for running slcan without an adapter: the host's
// SlcanTransport opens the slave (what /dev/ttyACM0 is for a CANable), a simulated base's
// SlcanTransport the master. Used by the samples and the tests.
#pragma once

#include "intentnav/core/status.h"

namespace intentnav::can {

// Both descriptors are owned by the caller (hand them to SlcanTransport(fd, options)).
Status OpenPtyPair(int* master, int* slave);

}  // namespace intentnav::can
