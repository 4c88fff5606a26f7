// A minimal AgileX UGV v2 base written from the protocol manual for the peer tests: raw
// frames on a loopback bus end (0x211 status every 20 ms with the byte layout of the
// manual, 0x421 to enter CAN mode), every 0x111 recorded as it arrived. Deliberately not
// the SDK's codec or simulated base.
#pragma once

#include <cstdint>
#include <vector>

#include "intentnav/can/frame_transport.h"

namespace intentnav::can::test {

class ManualAgilexBase {
 public:
  struct Command {
    double t;
    int16_t linear_mm_s, angular_mrad_s;
  };
  explicit ManualAgilexBase(FrameTransport* end) : end_(end) {}

  uint8_t vehicle_state = 0;  // 0 normal, 1 e-stop, 2 exception
  uint16_t error_bits = 0;
  bool rc = false;

  // Reads what the host sent, then sends the 20 ms status when due.
  void Step(double now) {
    rx_.clear();
    (void)end_->Receive(&rx_);
    for (const CanFrame& f : rx_) {
      if (f.id == 0x421 && f.dlc >= 1) can_mode_ = f.data[0] == 0x01;
      if (f.id == 0x111 && f.dlc == 8) {
        commands.push_back({now, static_cast<int16_t>(f.data[0] << 8 | f.data[1]),
                            static_cast<int16_t>(f.data[2] << 8 | f.data[3])});
      }
    }
    if (now + 1e-9 < next_status_) return;
    next_status_ = now + 0.02;
    CanFrame s;
    s.id = 0x211;
    s.dlc = 8;
    s.data[0] = vehicle_state;
    s.data[1] = rc ? 3 : (can_mode_ ? 1 : 0);
    s.data[2] = 0x00;
    s.data[3] = 0xF0;  // 24.0 V
    s.data[4] = static_cast<uint8_t>(error_bits >> 8);
    s.data[5] = static_cast<uint8_t>(error_bits & 0xFF);
    s.data[7] = counter_++;
    (void)end_->Send(s);
  }

  std::vector<Command> commands;

 private:
  FrameTransport* end_;
  std::vector<CanFrame> rx_;
  bool can_mode_ = false;
  double next_status_ = 0.0;
  uint8_t counter_ = 0;
};

}  // namespace intentnav::can::test
