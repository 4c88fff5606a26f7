// The transport interface every CAN protocol talks through: non-blocking send and receive
// of CanFrames plus bus health. Implementations: SocketCAN (Linux CAN_RAW), slcan (Lawicel
// ASCII over a serial device) and an in-process loopback pair for tests and simulated peers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/can_frame.h"
#include "intentnav/core/status.h"

namespace intentnav::can {

enum class BusState : int { kActive = 0, kWarning = 1, kPassive = 2, kBusOff = 3, kClosed = 4 };

struct BusHealth {
  BusState state = BusState::kClosed;
  uint64_t tx_frames = 0, rx_frames = 0;
  uint64_t tx_dropped = 0;    // queue full (ENOBUFS / device busy) after back-off
  uint64_t error_frames = 0;  // error frames or device error replies seen
  uint64_t restarts = 0;      // bus-off recoveries observed
  std::string last_error;     // human-readable, empty when none
};

class FrameTransport {
 public:
  virtual ~FrameTransport() = default;
  virtual const char* name() const = 0;
  // Queues one frame; kInvalidArgument for an invalid frame, kNotReady when the bus is off
  // or the transport closed, kBufferTooSmall when the queue stays full after back-off.
  virtual Status Send(const CanFrame& frame) = 0;
  // Appends every frame received so far (never blocks) and returns how many.
  virtual Status Receive(std::vector<CanFrame>* frames, std::size_t max_frames = 256) = 0;
  virtual BusHealth Health() const = 0;
  virtual void Close() = 0;
};

}  // namespace intentnav::can
