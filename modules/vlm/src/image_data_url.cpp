#include "intentnav/vlm/image_data_url.h"

#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "intentnav/codec/jpeg_codec.h"
#include "intentnav/codec/png_codec.h"

namespace intentnav::vlm {

std::string Base64(const unsigned char* data, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const uint32_t v = (uint32_t{data[i]} << 16) | (uint32_t{data[i + 1]} << 8) | data[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < size) {
    const bool two = i + 1 < size;
    const uint32_t v = (uint32_t{data[i]} << 16) | (two ? uint32_t{data[i + 1]} << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

Status ImageDataUrl(const cv::Mat& rgb, ImageFormat format, int size, int quality,
                    std::string* url) {
  if (url == nullptr) return Status(StatusCode::kNullArgument, "URL output is NULL");
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    return Status(StatusCode::kUnsupportedEncoding, "image must be non-empty 8-bit RGB");
  }
  cv::Mat image = rgb;
  if (size > 0 && (rgb.cols != size || rgb.rows != size)) {
    cv::resize(rgb, image, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  }
  std::vector<uint8_t> bytes;
  if (format == ImageFormat::kPng) {
    INTENTNAV_RETURN_IF_ERROR(codec::EncodePng(image, codec::ChannelOrder::kRgb, &bytes));
    *url = "data:image/png;base64,";
  } else {
    INTENTNAV_RETURN_IF_ERROR(codec::EncodeJpeg(image, codec::ChannelOrder::kRgb, quality, &bytes));
    *url = "data:image/jpeg;base64,";
  }
  *url += Base64(bytes.data(), bytes.size());
  return Status::Ok();
}

}  // namespace intentnav::vlm
