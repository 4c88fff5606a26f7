#include "intentnav/map/depth_image.h"

#include <cmath>
#include <string>

namespace intentnav::map {

namespace {
constexpr int32_t kMaxDimension = 8192;
constexpr double kDegree = M_PI / 180.0;
}  // namespace

bool RowSpan(std::size_t stride, int32_t rows, std::size_t row_bytes, std::size_t* span) {
  if (rows <= 0) return false;
  std::size_t before_last = 0;
  if (__builtin_mul_overflow(stride, static_cast<std::size_t>(rows - 1), &before_last)) {
    return false;
  }
  return !__builtin_add_overflow(before_last, row_bytes, span);
}

Status ValidateRowStride(std::size_t stride, std::size_t row_bytes, const char* what) {
  if (stride > kMaxRowStride) {
    return Status(StatusCode::kSizeMismatch, std::string(what) + " stride " +
                                                 std::to_string(stride) +
                                                 " bytes is above the limit of 1 MiB per row");
  }
  if (stride < row_bytes) {
    return Status(StatusCode::kSizeMismatch,
                  std::string(what) + " stride " + std::to_string(stride) +
                      " bytes is smaller than a row (" + std::to_string(row_bytes) + ")");
  }
  return Status::Ok();
}

Status ValidatePlausibleIntrinsics(const PinholeIntrinsics& k, int32_t width, int32_t height,
                                   const char* what) {
  const std::string name(what);
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
      !std::isfinite(k.cy)) {
    return Status(StatusCode::kNonFinite, name + " intrinsics contain NaN or inf");
  }
  if (k.fx <= 0.0 || k.fy <= 0.0) {
    return Status(StatusCode::kInvalidArgument, name + " intrinsics fx and fy must be positive");
  }
  const double hfov = 2.0 * std::atan(0.5 * width / k.fx);
  const double vfov = 2.0 * std::atan(0.5 * height / k.fy);
  if (hfov < kMinPlausibleFov * kDegree || hfov > kMaxPlausibleFov * kDegree ||
      vfov > kMaxPlausibleFov * kDegree) {
    return Status(StatusCode::kInvalidArgument,
                  name + " intrinsics give a field of view outside 0.5 .. 170 degrees");
  }
  const double aspect = k.fy / k.fx;
  if (aspect < 1.0 / kMaxPixelAspect || aspect > kMaxPixelAspect) {
    return Status(StatusCode::kInvalidArgument,
                  name + " intrinsics fy / fx is outside [0.5, 2] (non-square pixels)");
  }
  if (k.cx < -0.5 * width || k.cx > 1.5 * width || k.cy < -0.5 * height || k.cy > 1.5 * height) {
    return Status(StatusCode::kInvalidArgument,
                  name + " principal point lies farther than half the image outside it");
  }
  return Status::Ok();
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
  if (image.stride_bytes != 0) {
    INTENTNAV_RETURN_IF_ERROR(ValidateRowStride(image.stride_bytes, min_stride, "depth"));
    if (image.stride_bytes % bytes_per_pixel != 0) {
      return Status(StatusCode::kSizeMismatch, "depth stride " +
                                                   std::to_string(image.stride_bytes) +
                                                   " bytes is not a multiple of the pixel size");
    }
  }
  INTENTNAV_RETURN_IF_ERROR(ValidatePlausibleIntrinsics(k, image.width, image.height, "depth"));
  return Status::Ok();
}

}  // namespace intentnav::map
