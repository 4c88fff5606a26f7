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
