// Linux SocketCAN (CAN_RAW) transport: non-blocking raw socket bound to one interface, with
// kernel id filters and error frames decoded into BusHealth. The frame conversions and the
// error-frame decoder are free functions so they are testable on kernels without CAN.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/frame_transport.h"

struct can_frame;  // <linux/can.h>

namespace intentnav::can {

// Kernel filter: a frame passes when (rx_id & mask) == (id & mask). `extended` selects
// whether the filter matches 29-bit (true) or 11-bit (false) frames only.
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
  bool extended = false;
};

struct SocketCanOptions {
  std::vector<CanFilter> filters;  // empty: receive everything
  bool receive_own = false;        // CAN_RAW_RECV_OWN_MSGS
  int send_retries = 5;            // ENOBUFS back-off attempts (1 ms, doubling)
};

// CanFrame <-> struct can_frame (EFF/RTR flags, id masks). ToKernelFrame fails with
// kInvalidArgument for an invalid frame; FromKernelFrame fails for an error frame.
Status ToKernelFrame(const CanFrame& frame, struct can_frame* out);
Status FromKernelFrame(const struct can_frame& in, CanFrame* out);

// Kernel filter for CAN_RAW_FILTER: id with EFF flag, mask covering the EFF and RTR flags so
// an 11-bit filter never matches 29-bit frames (and remote frames are not passed).
void ToKernelFilter(const CanFilter& filter, uint32_t* can_id, uint32_t* can_mask);

// Updates `health` from one CAN_ERR_FLAG frame (state, counters, last_error).
void ApplyErrorFrame(const struct can_frame& frame, BusHealth* health);

class SocketCanTransport : public FrameTransport {
 public:
  SocketCanTransport() = default;
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  // kNotReady "kernel has no CAN support" when AF_CAN is missing; kInvalidArgument naming
  // the interface when it does not exist.
  Status Open(const std::string& interface, SocketCanOptions options = {});

  const char* name() const override { return "socketcan"; }
  Status Send(const CanFrame& frame) override;
  Status Receive(std::vector<CanFrame>* frames, std::size_t max_frames = 256) override;
  BusHealth Health() const override { return health_; }
  void Close() override;

 private:
  int fd_ = -1;
  std::string interface_;
  SocketCanOptions options_;
  BusHealth health_;
};

}  // namespace intentnav::can
