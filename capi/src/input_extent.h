// How far a caller's input buffer reaches, checked before the core reads it: every
// stride x rows and width x bytes-per-pixel product is overflow-checked, and when the caller
// says how many bytes it handed over (data_size / mask_size, appended in 0.5), the claimed
// geometry must fit in them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "intentnav/core/status.h"

namespace intentnav::capi {

// Whether a caller struct of `struct_size` bytes includes the member ending at `end`
// (a field appended after the caller's header version is absent, not garbage).
inline bool HasField(uint32_t struct_size, std::size_t end) { return struct_size >= end; }

// An image of width x height pixels of `pixel_bytes`, rows `stride` bytes apart (0:
// packed): kSizeMismatch when the extent overflows, kBufferTooSmall when `data_size`
// (0: unknown) is below it. Sides and strides the core refuses anyway pass through.
Status CheckImageExtent(const char* what, int32_t width, int32_t height, std::size_t stride,
                        std::size_t pixel_bytes, std::size_t data_size);

// `count` points of 3 floats, `stride_floats` apart: kSizeMismatch for a stride above
// kMaxLidarStrideFloats or an overflowing extent, kBufferTooSmall when `data_size` (bytes,
// 0: unknown) is below it.
constexpr std::size_t kMaxLidarStrideFloats = 1024;
Status CheckPointExtent(std::size_t count, std::size_t stride_floats, std::size_t data_size);

}  // namespace intentnav::capi
