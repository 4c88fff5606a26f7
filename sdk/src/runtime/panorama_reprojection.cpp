#include "intentnav/runtime/panorama_reprojection.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace intentnav::runtime {

Status PanoramaReprojector::Configure(int32_t pw, int32_t ph, const PanoramaViewOptions& v) {
  if (pw <= 1 || ph <= 1 || pw > 16384 || ph > 8192)
    return Status(StatusCode::kSizeMismatch, "panorama size out of range");
  if (v.width <= 0 || v.height <= 0 || v.width > 8192 || v.height > 8192) {
    return Status(StatusCode::kSizeMismatch, "view size out of range");
  }
  if (!(v.hfov > 0.0 && v.hfov < M_PI) || !std::isfinite(v.yaw_offset) || !std::isfinite(v.pitch)) {
    return Status(StatusCode::kInvalidArgument, "view hfov must be in (0, pi) and angles finite");
  }
  intrinsics_ = map::IntrinsicsFromHfov(v.width, v.height, v.hfov);
  map_x_.create(v.height, v.width, CV_32FC1);
  map_y_.create(v.height, v.width, CV_32FC1);
  const double cy = std::cos(v.yaw_offset), sy = std::sin(v.yaw_offset);
  const double cp = std::cos(v.pitch), sp = std::sin(v.pitch);
  for (int r = 0; r < v.height; ++r) {
    for (int c = 0; c < v.width; ++c) {
      // Ray in the view's body frame (x forward, y left, z up), then pitch (about y) and yaw.
      const double x0 = 1.0, y0 = -(c - intrinsics_.cx) / intrinsics_.fx,
                   z0 = -(r - intrinsics_.cy) / intrinsics_.fy;
      const double x1 = cp * x0 - sp * z0, z1 = sp * x0 + cp * z0;
      const double x = cy * x1 - sy * y0, y = sy * x1 + cy * y0;
      const double azimuth = std::atan2(y, x);  // CCW from forward
      const double elevation = std::atan2(z1, std::hypot(x, y));
      // Centre column = azimuth 0, azimuth grows to the left (smaller u).
      map_x_.at<float>(r, c) = static_cast<float>((0.5 - azimuth / (2.0 * M_PI)) * pw - 0.5);
      map_y_.at<float>(r, c) = static_cast<float>((0.5 - elevation / M_PI) * ph - 0.5);
    }
  }
  pano_w_ = pw;
  pano_h_ = ph;
  return Status::Ok();
}

Status PanoramaReprojector::Reproject(const cv::Mat& panorama, cv::Mat* out) const {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "output is NULL");
  if (map_x_.empty()) return Status(StatusCode::kNotReady, "reprojector is not configured");
  if (panorama.cols != pano_w_ || panorama.rows != pano_h_) {
    return Status(StatusCode::kSizeMismatch, "panorama size differs from the configured one");
  }
  if (panorama.type() != CV_8UC3)
    return Status(StatusCode::kUnsupportedEncoding, "panorama must be 8-bit RGB");
  // Wrap around in azimuth: BORDER_WRAP joins the panorama's left and right edges.
  cv::remap(panorama, *out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_WRAP);
  return Status::Ok();
}

}  // namespace intentnav::runtime
