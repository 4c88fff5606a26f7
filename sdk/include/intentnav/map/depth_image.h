// Depth image vocabulary: a non-owning view of caller memory plus pinhole intrinsics.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "intentnav/core/status.h"

namespace intentnav::map {

enum class DepthEncoding : int {
  kFloat32Metres = 0,      // z-depth in metres; 0, NaN, inf and negatives mean "no return"
  kUint16Millimetres = 1,  // z-depth in millimetres; 0 means "no return"
};

struct DepthImageView {
  const void* data = nullptr;
  int32_t width = 0;
  int32_t height = 0;
  std::size_t stride_bytes = 0;  // bytes per row; 0 means tightly packed
  DepthEncoding encoding = DepthEncoding::kFloat32Metres;
};

// Pinhole intrinsics of the optical frame (x right, y down, z forward), in pixels.
struct PinholeIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

// Bytes a row stride may span at most: a larger one (2^40, SIZE_MAX - 3) is a corrupted
// value, and stride x rows of it would wrap around or leave the caller's buffer.
constexpr std::size_t kMaxRowStride = std::size_t{1} << 20;

// stride * (rows - 1) + row_bytes without wrapping around: false on overflow or rows < 1.
bool RowSpan(std::size_t stride, int32_t rows, std::size_t row_bytes, std::size_t* span);

// A row stride of at least row_bytes and at most kMaxRowStride (kSizeMismatch otherwise).
Status ValidateRowStride(std::size_t stride, std::size_t row_bytes, const char* what);

// Plausible pinhole intrinsics for a width x height image: finite, fx, fy > 0, horizontal
// field of view in [kMinPlausibleFov, kMaxPlausibleFov] degrees (vertical at most the
// maximum), fy / fx in [1 / kMaxPixelAspect, kMaxPixelAspect], principal point within half
// the image size outside the image. kInvalidArgument / kNonFinite otherwise.
constexpr double kMinPlausibleFov = 0.5;    // degrees
constexpr double kMaxPlausibleFov = 170.0;  // degrees
constexpr double kMaxPixelAspect = 2.0;
Status ValidatePlausibleIntrinsics(const PinholeIntrinsics& intrinsics, int32_t width,
                                   int32_t height, const char* what);

// Checks pointer, dimensions, stride, encoding and intrinsics; never inspects pixels.
Status ValidateDepthImage(const DepthImageView& image, const PinholeIntrinsics& intrinsics);

// Intrinsics of a centred pinhole camera with the given horizontal field of view (rad),
// square pixels, pixel centres on integer coordinates (OpenCV). Header-only so the simulator
// and C API samples share it without linking the core.
inline PinholeIntrinsics IntrinsicsFromHfov(int32_t width, int32_t height, double hfov) {
  const double f = 0.5 * width / std::tan(0.5 * hfov);
  return PinholeIntrinsics{f, f, 0.5 * (width - 1), 0.5 * (height - 1)};
}

}  // namespace intentnav::map
