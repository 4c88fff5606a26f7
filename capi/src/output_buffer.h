// The output side of the C API's buffer conventions (input_extent.h is the input side).
// A getter that fills a caller buffer reports the size it needs before anything else, so
// one call with a NULL buffer and capacity 0 asks for the size; NULL with a non-zero
// capacity is a caller error; a buffer below the size is BUFFER_TOO_SMALL naming both
// sizes, with nothing written. Caller structs are written up to their struct_size only, so
// a caller built against an older, shorter struct keeps working.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "intentnav/core/status.h"

namespace cv {
class Mat;
}  // namespace cv

namespace intentnav::capi {

// kNullArgument "<name> is NULL with a non-zero capacity" for that combination.
Status CheckOutputBuffer(const void* buffer, std::size_t capacity, const char* name);

// kBufferTooSmall "capacity <capacity><unit> is below the <needed> <what>" when `needed`
// units do not fit in `capacity`.
Status CheckCapacity(std::size_t capacity, std::size_t needed, const std::string& what,
                     const char* unit = "");

// The convention once the size has been reported: a NULL buffer was only a size query;
// otherwise the capacity check, then `copy()` writes the caller's buffer.
template <typename Copy>
Status CopyToCaller(const void* buffer, std::size_t capacity, std::size_t needed,
                    const std::string& what, Copy&& copy, const char* unit = "") {
  if (buffer == nullptr) return Status::Ok();
  INTENTNAV_RETURN_IF_ERROR(CheckCapacity(capacity, needed, what, unit));
  copy();
  return Status::Ok();
}

// Copies a library-side struct into a caller struct of `dst->struct_size` bytes (checked
// to be at least the first released layout); the caller's struct_size is kept.
template <typename T>
void CopyOut(T* dst, T value) {
  value.struct_size = dst->struct_size;
  std::memcpy(dst, &value, std::min<std::size_t>(dst->struct_size, sizeof(T)));
}

// CopyOut for an array: elements are laid out `dst[0].struct_size` bytes apart, the
// caller's size, not ours.
template <typename T>
void CopyOutArray(T* dst, const std::vector<T>& values) {
  const std::size_t element = dst[0].struct_size;
  auto* bytes = reinterpret_cast<unsigned char*>(dst);
  for (std::size_t i = 0; i < values.size(); ++i) {
    T v = values[i];
    v.struct_size = static_cast<uint32_t>(element);
    std::memcpy(bytes + i * element, &v, std::min(element, sizeof(T)));
  }
}

// Output arguments of the image getters: width and height are required, rgb may be NULL
// (a size query) only with capacity 0.
Status CheckImageOutput(const uint8_t* rgb, std::size_t capacity, const int32_t* width,
                        const int32_t* height);

// Reports an 8-bit RGB image's size and copies it tightly packed (rows of width x 3 bytes)
// into `rgb` under the convention above; `what` names it in messages.
Status CopyImageToCaller(const cv::Mat& image, const char* what, uint8_t* rgb, std::size_t capacity,
                         int32_t* width, int32_t* height);

}  // namespace intentnav::capi
