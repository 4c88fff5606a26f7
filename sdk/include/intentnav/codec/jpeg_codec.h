// Baseline JPEG with libjpeg-turbo's libjpeg API. Encoding writes the bytes OpenCV 4.6's
// cv::imencode(".jpg", bgr, {IMWRITE_JPEG_QUALITY, q}) writes (JFIF header, 4:2:0 chroma,
// standard Huffman tables, no restart markers); decoding gives the pixels of
// cv::imdecode(..., IMREAD_COLOR) for the images it accepts. Both libraries' errors become
// Status values: nothing here exits, aborts or throws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/codec/channel_order.h"
#include "intentnav/core/status.h"

namespace intentnav::codec {

// Encodes an 8-bit, 3-channel image (`order` says which channel is red) at `quality` in
// [1, 100] into `jpeg` (replaced). kUnsupportedEncoding for any other image type or an empty
// image, kInvalidArgument for a quality outside [1, 100], kNullArgument for a null output,
// kOutOfMemory or kInternal when libjpeg fails.
Status EncodeJpeg(const cv::Mat& image, ChannelOrder order, int quality,
                  std::vector<uint8_t>* jpeg);

// The largest image DecodeJpeg allocates by default (64 Mpx, 192 MiB of pixels): a header
// alone can claim 65500 x 65500.
constexpr int64_t kDefaultMaxJpegPixels = int64_t{1} << 26;

// Decodes a JPEG (grayscale or YCbCr/RGB; CMYK is refused) into a CV_8UC3 image in `order`.
// kUnsupportedEncoding for anything that is not a complete, intact JPEG: garbage, a
// truncated stream, corrupt entropy-coded data (libjpeg's "corrupt data" warnings count as
// errors here; OpenCV would return the damaged pixels), an image over `max_pixels`.
// kNullArgument for a null input or output. `image` is left empty on error.
Status DecodeJpeg(const uint8_t* data, std::size_t size, ChannelOrder order, cv::Mat* image,
                  int64_t max_pixels = kDefaultMaxJpegPixels);
inline Status DecodeJpeg(const std::vector<uint8_t>& jpeg, ChannelOrder order, cv::Mat* image,
                         int64_t max_pixels = kDefaultMaxJpegPixels) {
  return DecodeJpeg(jpeg.data(), jpeg.size(), order, image, max_pixels);
}

}  // namespace intentnav::codec
