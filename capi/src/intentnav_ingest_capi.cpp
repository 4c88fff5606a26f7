// The C API of the navigator's ingest: poses, depth frames, LiDAR scans, RGB frames and
// detections. Every caller struct and buffer is checked (struct size, encodings, finite
// values, how far the data reaches) before the core reads it; the core then validates
// timing and geometry and leaves its state unchanged on any error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "capi_internal.h"
#include "input_extent.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

namespace rt = intentnav::runtime;

static_assert(static_cast<int>(rt::PixelEncoding::kRgb8) == INTENTNAV_PIXEL_RGB8, "pinned");
static_assert(static_cast<int>(rt::PixelEncoding::kBgr8) == INTENTNAV_PIXEL_BGR8, "pinned");

constexpr std::size_t kMaxDetections = 1024;
constexpr int64_t kMaxBoxPixels = int64_t{1} << 26;

// Unit quaternion (w, x, y, z) + position -> pose. Norm must be within 1e-3 of 1.
Status ToPose(const double position[3], const double q[4], const char* what,
              intentnav::Pose3* out) {
  if (!Finite(position, 3) || !Finite(q, 4)) {
    return Status(StatusCode::kNonFinite, std::string(what) + " contains NaN or inf");
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::fabs(norm - 1.0) > 1e-3) {
    return Status(StatusCode::kInvalidArgument, std::string(what) +
                                                    " orientation is not a unit quaternion (norm " +
                                                    std::to_string(norm) + ")");
  }
  const Eigen::Quaterniond quat(q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm);
  *out = intentnav::Pose3::Identity();
  out->linear() = quat.toRotationMatrix();
  out->translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  return Status::Ok();
}

}  // namespace

extern "C" {

intentnav_status intentnav_navigator_push_pose(intentnav_navigator* navigator,
                                               const intentnav_pose* pose) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (pose == nullptr) return Fail(navigator, StatusCode::kNullArgument, "pose is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(pose, offsetof(intentnav_pose, orientation) + 4 * sizeof(double),
                                 "intentnav_pose"));
  intentnav::Pose3 body;
  INTENTNAV_RECORD_IF_ERROR(navigator, ToPose(pose->position, pose->orientation, "pose", &body));
  return Record(navigator, navigator->nav->PushPose(pose->stamp, body));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_depth(intentnav_navigator* navigator,
                                                const intentnav_depth_frame* frame) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (frame == nullptr) return Fail(navigator, StatusCode::kNullArgument, "depth frame is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(frame,
                      offsetof(intentnav_depth_frame, camera_orientation) + 4 * sizeof(double),
                      "intentnav_depth_frame"));
  intentnav::runtime::DepthFrame f;
  f.stamp = frame->stamp;
  f.image.data = frame->data;
  f.image.width = frame->width;
  f.image.height = frame->height;
  f.image.stride_bytes = frame->stride_bytes;
  if (frame->encoding != INTENTNAV_DEPTH_FLOAT32_M &&
      frame->encoding != INTENTNAV_DEPTH_UINT16_MM) {
    return Fail(navigator, StatusCode::kUnsupportedEncoding,
                "depth encoding " + std::to_string(frame->encoding) +
                    " is not FLOAT32_M (0) or UINT16_MM (1)");
  }
  f.image.encoding = static_cast<intentnav::map::DepthEncoding>(frame->encoding);
  const std::size_t data_size =
      HasField(frame->struct_size, offsetof(intentnav_depth_frame, data_size) + sizeof(size_t))
          ? frame->data_size
          : 0;
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckImageExtent("depth", frame->width, frame->height, frame->stride_bytes,
                                  frame->encoding == INTENTNAV_DEPTH_FLOAT32_M ? 4 : 2, data_size));
  f.intrinsics = {frame->fx, frame->fy, frame->cx, frame->cy};
  if (frame->has_camera_pose) {
    f.has_camera_pose = true;
    INTENTNAV_RECORD_IF_ERROR(navigator, ToPose(frame->camera_position, frame->camera_orientation,
                                                "camera pose", &f.camera_pose));
  }
  return Record(navigator, navigator->nav->PushDepth(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_lidar(intentnav_navigator* navigator,
                                                const intentnav_lidar_scan* scan) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (scan == nullptr) return Fail(navigator, StatusCode::kNullArgument, "LiDAR scan is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(scan, offsetof(intentnav_lidar_scan, frame) + sizeof(int32_t),
                                 "intentnav_lidar_scan"));
  if (scan->frame != INTENTNAV_POINTS_SENSOR && scan->frame != INTENTNAV_POINTS_WORLD) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "LiDAR frame " + std::to_string(scan->frame) + " is not SENSOR (0) or WORLD (1)");
  }
  const std::size_t data_size =
      HasField(scan->struct_size, offsetof(intentnav_lidar_scan, data_size) + sizeof(size_t))
          ? scan->data_size
          : 0;
  INTENTNAV_RECORD_IF_ERROR(navigator,
                            CheckPointExtent(scan->count, scan->stride_floats, data_size));
  intentnav::runtime::LidarFrame f;
  f.stamp = scan->stamp;
  f.scan.points = scan->points;
  f.scan.count = scan->count;
  f.scan.stride_floats = scan->stride_floats == 0 ? 3 : scan->stride_floats;
  f.scan.frame = static_cast<intentnav::map::PointFrame>(scan->frame);
  return Record(navigator, navigator->nav->PushLidar(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_rgb(intentnav_navigator* navigator,
                                              const intentnav_rgb_frame* frame) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (frame == nullptr) return Fail(navigator, StatusCode::kNullArgument, "RGB frame is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(frame, offsetof(intentnav_rgb_frame, cy) + sizeof(double),
                                 "intentnav_rgb_frame"));
  if (frame->data == nullptr) return Fail(navigator, StatusCode::kNullArgument, "RGB data is NULL");
  if (frame->encoding != INTENTNAV_PIXEL_RGB8 && frame->encoding != INTENTNAV_PIXEL_BGR8) {
    return Fail(navigator, StatusCode::kUnsupportedEncoding,
                "RGB encoding " + std::to_string(frame->encoding) + " is not RGB8 (0) or BGR8 (1)");
  }
  const double k[4] = {frame->fx, frame->fy, frame->cx, frame->cy};
  if (!std::isfinite(frame->stamp) || !Finite(k, 4)) {
    return Fail(navigator, StatusCode::kNonFinite, "RGB stamp or intrinsics contain NaN or inf");
  }
  const bool no_intrinsics = k[0] == 0.0 && k[1] == 0.0 && k[2] == 0.0 && k[3] == 0.0;
  if (!no_intrinsics && !(k[0] > 0.0 && k[1] > 0.0)) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "RGB intrinsics need fx > 0 and fy > 0 (or all zero for the default)");
  }
  const std::size_t data_size =
      HasField(frame->struct_size, offsetof(intentnav_rgb_frame, data_size) + sizeof(size_t))
          ? frame->data_size
          : 0;
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckImageExtent("RGB", frame->width, frame->height,
                                                        frame->stride_bytes, 3, data_size));
  intentnav::runtime::RgbFrame f;
  f.stamp = frame->stamp;
  f.data = frame->data;
  f.width = frame->width;
  f.height = frame->height;
  f.stride_bytes = frame->stride_bytes;
  f.encoding = static_cast<intentnav::runtime::PixelEncoding>(frame->encoding);
  f.panorama = frame->panorama != 0;
  f.intrinsics = {k[0], k[1], k[2], k[3]};
  return Record(navigator, navigator->nav->PushRgb(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_detections(intentnav_navigator* navigator, double stamp,
                                                     const intentnav_detection* detections,
                                                     size_t count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (detections == nullptr && count > 0) {
    return Fail(navigator, StatusCode::kNullArgument, "detections is NULL with a non-zero count");
  }
  if (count > kMaxDetections) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                std::to_string(count) + " detections exceed the 1024 of one frame");
  }
  if (!std::isfinite(stamp)) {
    return Fail(navigator, StatusCode::kNonFinite, "detection stamp is not finite");
  }
  constexpr std::size_t v0_end = offsetof(intentnav_detection, mask) + sizeof(const uint8_t*);
  std::vector<intentnav::target::Detection> dets(count);
  std::size_t element = 0;
  if (count > 0) {
    INTENTNAV_RECORD_IF_ERROR(navigator,
                              CheckStructSize(detections, v0_end, "intentnav_detection"));
    element = detections[0].struct_size;
    if (element % alignof(intentnav_detection) != 0) {
      return Fail(navigator, StatusCode::kStructSize,
                  "intentnav_detection.struct_size " + std::to_string(element) +
                      " is not a multiple of its alignment");
    }
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(detections);
  for (std::size_t i = 0; i < count; ++i) {
    const auto* d = reinterpret_cast<const intentnav_detection*>(bytes + i * element);
    const std::string which = "detections[" + std::to_string(i) + "]";
    if (d->struct_size != element) {
      return Fail(navigator, StatusCode::kStructSize,
                  which + ".struct_size differs from detections[0].struct_size");
    }
    if (d->label == nullptr) {
      return Fail(navigator, StatusCode::kNullArgument, which + ".label is NULL");
    }
    if (!std::isfinite(d->confidence)) {
      return Fail(navigator, StatusCode::kNonFinite, which + ".confidence is not finite");
    }
    if (d->x1 <= d->x0 || d->y1 <= d->y0) {
      return Fail(navigator, StatusCode::kInvalidArgument,
                  which + " box (" + std::to_string(d->x0) + ", " + std::to_string(d->y0) +
                      ") .. (" + std::to_string(d->x1) + ", " + std::to_string(d->y1) +
                      ") is empty or inverted");
    }
    // Each span is checked before the product: two spans of up to 2^32 - 1 overflow int64
    // (found by fuzz_capi_ingest).
    const int64_t w = static_cast<int64_t>(d->x1) - d->x0;
    const int64_t h = static_cast<int64_t>(d->y1) - d->y0;
    if (w > kMaxBoxPixels || h > kMaxBoxPixels || w * h > kMaxBoxPixels) {
      return Fail(navigator, StatusCode::kInvalidArgument,
                  which + " box is " + std::to_string(w) + " x " + std::to_string(h) +
                      " pixels, above 2^26");
    }
    const int64_t area = w * h;
    intentnav::target::Detection& out = dets[i];
    out.label = d->label;
    out.confidence = d->confidence;
    out.x0 = d->x0;
    out.y0 = d->y0;
    out.x1 = d->x1;
    out.y1 = d->y1;
    if (d->mask != nullptr &&
        HasField(d->struct_size, offsetof(intentnav_detection, mask_size) + sizeof(size_t)) &&
        d->mask_size != 0 && d->mask_size < static_cast<std::size_t>(area)) {
      return Fail(navigator, StatusCode::kBufferTooSmall,
                  which + ".mask_size " + std::to_string(d->mask_size) + " bytes is below the " +
                      std::to_string(area) + " of its box");
    }
    if (d->mask != nullptr) out.mask.assign(d->mask, d->mask + area);
  }
  return Record(navigator, navigator->nav->PushDetections(stamp, dets));
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
