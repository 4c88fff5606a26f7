// The channel order of an 8-bit, 3-channel image handed to or asked of the codecs.
#pragma once

namespace intentnav::codec {

enum class ChannelOrder {
  kRgb,  // the SDK's order (camera frames, the BEV render)
  kBgr,  // OpenCV's order
};

}  // namespace intentnav::codec
