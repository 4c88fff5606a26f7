#include "intentnav/can/can_frame.h"

#include <cstdio>

namespace intentnav::can {

bool IsValid(const CanFrame& f) {
  return f.dlc <= 8 && f.id <= (f.extended ? kExtendedIdMask : kStandardIdMask);
}

std::string ToString(const CanFrame& f) {
  char buf[64];
  int n = std::snprintf(buf, sizeof buf, f.extended ? "0x%08X [%u]" : "0x%03X [%u]", f.id,
                        static_cast<unsigned>(f.dlc));
  std::string s(buf, static_cast<std::size_t>(n));
  if (f.remote) return s + " RTR";
  for (uint8_t i = 0; i < f.dlc && i < 8; ++i) {
    n = std::snprintf(buf, sizeof buf, " %02X", f.data[i]);
    s.append(buf, static_cast<std::size_t>(n));
  }
  return s;
}

}  // namespace intentnav::can
