#include "output_buffer.h"

#include <opencv2/core.hpp>

namespace intentnav::capi {

Status CheckOutputBuffer(const void* buffer, std::size_t capacity, const char* name) {
  if (buffer == nullptr && capacity > 0) {
    return Status(StatusCode::kNullArgument,
                  std::string(name) + " is NULL with a non-zero capacity");
  }
  return Status::Ok();
}

Status CheckCapacity(std::size_t capacity, std::size_t needed, const std::string& what,
                     const char* unit) {
  if (capacity < needed) {
    return Status(StatusCode::kBufferTooSmall, "capacity " + std::to_string(capacity) + unit +
                                                   " is below the " + std::to_string(needed) + " " +
                                                   what);
  }
  return Status::Ok();
}

Status CheckImageOutput(const uint8_t* rgb, std::size_t capacity, const int32_t* width,
                        const int32_t* height) {
  if (width == nullptr || height == nullptr) {
    return Status(StatusCode::kNullArgument, "width or height is NULL");
  }
  return CheckOutputBuffer(rgb, capacity, "rgb");
}

Status CopyImageToCaller(const cv::Mat& image, const char* what, uint8_t* rgb, std::size_t capacity,
                         int32_t* width, int32_t* height) {
  if (image.empty() || image.type() != CV_8UC3) {
    return Status(StatusCode::kInternal, std::string(what) + " is not an 8-bit RGB image");
  }
  *width = image.cols;
  *height = image.rows;
  const std::size_t row = static_cast<std::size_t>(image.cols) * 3;
  const std::size_t need = row * static_cast<std::size_t>(image.rows);
  return CopyToCaller(
      rgb, capacity, need,
      "of the " + std::to_string(image.cols) + " x " + std::to_string(image.rows) + " RGB " + what,
      [&] {
        for (int r = 0; r < image.rows; ++r) {
          std::memcpy(rgb + r * row, image.ptr<uint8_t>(r), row);
        }
      },
      " bytes");
}

}  // namespace intentnav::capi
