// PNG encoding with libpng. The bytes are those OpenCV 4.6's cv::imencode(".png") and
// cv::imwrite write with default parameters (filter SUB, zlib level 1, Z_RLE strategy), so
// images written before and after the move off opencv_imgcodecs are the same files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/codec/channel_order.h"
#include "intentnav/core/status.h"

namespace intentnav::codec {

// Encodes an 8-bit, 3-channel image (`order` says which channel is red) as an 8-bit RGB PNG
// into `png` (replaced). kUnsupportedEncoding for any other image type or an empty image,
// kNullArgument for a null output, kOutOfMemory or kInternal when libpng fails.
Status EncodePng(const cv::Mat& image, ChannelOrder order, std::vector<uint8_t>* png);

// EncodePng, then the bytes written to `path` (created or truncated); kIo when the file
// cannot be written completely.
Status WritePngFile(const cv::Mat& image, ChannelOrder order, const std::string& path);

}  // namespace intentnav::codec
