// CAN frames from fuzz bytes, shared by the AgileX and CANopen targets.
#pragma once

#include <cstdint>
#include <vector>

#include "fuzz_input.h"
#include "intentnav/can/can_frame.h"

namespace intentnav::fuzz {

// One frame: [id selector][id bytes][flags][data...]. `ids` are the protocol's own
// identifiers, chosen most of the time so the decoders get past their ID checks.
// dlc may exceed 8 (a frame IsValid() rejects): decoders must refuse it, not read past data.
inline can::CanFrame NextFrame(FuzzInput& in, const std::vector<uint32_t>& ids) {
  can::CanFrame f;
  const uint8_t sel = in.U8();
  const uint8_t flags = in.U8();
  if (sel < 224 && !ids.empty()) {
    f.id = ids[sel % ids.size()];
  } else {
    f.id = in.U32() & can::kExtendedIdMask;
  }
  f.extended = (flags & 0x80) != 0 && (flags & 0x40) != 0;  // rare
  f.remote = (flags & 0x30) == 0x30;                        // rare
  const uint8_t dlc_sel = flags & 0x0F;
  f.dlc = dlc_sel <= 8 ? dlc_sel : (dlc_sel == 15 ? 15 : 8);
  for (int i = 0; i < 8; ++i) f.data[i] = in.U8();
  f.stamp = 0.0;
  return f;
}

}  // namespace intentnav::fuzz
