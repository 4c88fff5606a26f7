#include "input_extent.h"

#include <string>

#include "intentnav/map/depth_image.h"

namespace intentnav::capi {

Status CheckImageExtent(const char* what, int32_t width, int32_t height, std::size_t stride,
                        std::size_t pixel_bytes, std::size_t data_size) {
  if (width <= 0 || height <= 0) return Status::Ok();  // the core names the bad side
  std::size_t row = 0;
  if (__builtin_mul_overflow(static_cast<std::size_t>(width), pixel_bytes, &row)) {
    return Status(StatusCode::kSizeMismatch, std::string(what) + " row size overflows");
  }
  const std::size_t step = stride == 0 ? row : stride;
  std::size_t extent = 0;
  if (!map::RowSpan(step, height, row, &extent)) {
    return Status(StatusCode::kSizeMismatch, std::string(what) + " stride " + std::to_string(step) +
                                                 " x " + std::to_string(height) +
                                                 " rows overflows");
  }
  if (data_size != 0 && extent > data_size) {
    return Status(StatusCode::kBufferTooSmall,
                  std::string(what) + " data_size " + std::to_string(data_size) +
                      " bytes is below the " + std::to_string(extent) + " that " +
                      std::to_string(width) + " x " + std::to_string(height) +
                      " pixels with stride " + std::to_string(step) + " span");
  }
  return Status::Ok();
}

Status CheckPointExtent(std::size_t count, std::size_t stride_floats, std::size_t data_size) {
  const std::size_t stride = stride_floats == 0 ? 3 : stride_floats;
  if (stride > kMaxLidarStrideFloats) {
    return Status(StatusCode::kSizeMismatch, "LiDAR point stride " + std::to_string(stride) +
                                                 " floats is above the limit of 1024");
  }
  if (count == 0) return Status::Ok();
  std::size_t floats = 0, bytes = 0;
  if (__builtin_mul_overflow(count - 1, stride, &floats) ||
      __builtin_add_overflow(floats, std::size_t{3}, &floats) ||
      __builtin_mul_overflow(floats, sizeof(float), &bytes)) {
    return Status(StatusCode::kSizeMismatch,
                  "LiDAR scan of " + std::to_string(count) + " points overflows");
  }
  if (data_size != 0 && bytes > data_size) {
    return Status(StatusCode::kBufferTooSmall,
                  "LiDAR data_size " + std::to_string(data_size) + " bytes is below the " +
                      std::to_string(bytes) + " that " + std::to_string(count) + " points span");
  }
  return Status::Ok();
}

}  // namespace intentnav::capi
