#include "intentnav/map/depth_image.h"

#include <cmath>
#include <string>

namespace intentnav::map {

namespace {
constexpr int32_t kMaxDimension = 8192;
}

Status ValidateDepthImage(const DepthImageView& image, const PinholeIntrinsics& k) {
  if (image.data == nullptr) return Status(StatusCode::kNullArgument, "depth data is NULL");
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxDimension ||
      image.height > kMaxDimension) {
    return Status(StatusCode::kSizeMismatch, "depth size " + std::to_string(image.width) + "x" +
                                                 std::to_string(image.height) +
                                                 " is outside 1..8192");
  }
  std::size_t bytes_per_pixel = 0;
  switch (image.encoding) {
    case DepthEncoding::kFloat32Metres:
      bytes_per_pixel = 4;
      break;
    case DepthEncoding::kUint16Millimetres:
      bytes_per_pixel = 2;
      break;
    default:
      return Status(StatusCode::kUnsupportedEncoding,
                    "depth encoding " + std::to_string(static_cast<int>(image.encoding)) +
                        " is not FLOAT32_M or UINT16_MM");
  }
  const std::size_t min_stride = bytes_per_pixel * static_cast<std::size_t>(image.width);
  if (image.stride_bytes != 0 &&
      (image.stride_bytes < min_stride || image.stride_bytes % bytes_per_pixel != 0)) {
    return Status(StatusCode::kSizeMismatch, "depth stride " + std::to_string(image.stride_bytes) +
                                                 " bytes is smaller than a row (" +
                                                 std::to_string(min_stride) +
                                                 ") or not a multiple of the pixel size");
  }
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
      !std::isfinite(k.cy)) {
    return Status(StatusCode::kNonFinite, "intrinsics contain NaN or inf");
  }
  if (k.fx <= 0.0 || k.fy <= 0.0) {
    return Status(StatusCode::kInvalidArgument, "intrinsics fx and fy must be positive");
  }
  return Status::Ok();
}

}  // namespace intentnav::map
