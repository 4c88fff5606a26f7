// One classic CAN 2.0 frame, independent of the transport (SocketCAN, slcan, loopback), so
// protocol code (AgileX v2, CANopen CiA 402) is testable without a CAN-capable kernel.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace intentnav::can {

constexpr uint32_t kStandardIdMask = 0x7FF;       // 11-bit
constexpr uint32_t kExtendedIdMask = 0x1FFFFFFF;  // 29-bit

struct CanFrame {
  uint32_t id = 0;        // 11- or 29-bit identifier (no flag bits)
  bool extended = false;  // 29-bit identifier
  bool remote = false;    // remote transmission request (no data)
  uint8_t dlc = 0;        // 0..8
  std::array<uint8_t, 8> data{};
  double stamp = 0.0;  // s, receive time (transport clock); 0 when unknown

  bool operator==(const CanFrame& o) const {
    return id == o.id && extended == o.extended && remote == o.remote && dlc == o.dlc &&
           data == o.data;
  }
};

// "0x111 [8] 01 02 ..." for logs and error messages.
std::string ToString(const CanFrame& frame);

// True when the identifier fits its format and dlc <= 8.
bool IsValid(const CanFrame& frame);

}  // namespace intentnav::can
