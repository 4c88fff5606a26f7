#include "intentnav/runtime/map_ingest.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "intentnav/target/lidar_target_locator.h"

namespace intentnav::runtime {

namespace {

// A camera is mounted on the robot: farther than this from the body is a caller error.
constexpr double kMaxCameraOffset = 50.0;
constexpr int32_t kMaxImageSide = 16384;

using Clock = LatencyClock;

Status CheckPosition(const Pose3& pose, const char* what) {
  if (pose.translation().cwiseAbs().maxCoeff() > kMaxAbsPosition) {
    return Status(StatusCode::kInvalidArgument,
                  std::string(what) + " is farther than 1e6 m from the origin");
  }
  return Status::Ok();
}

// A stream's next stamp: finite, not before the previous one, not a jump far past it.
Status CheckFrameStamp(double stamp, bool has_last, double last, const char* sensor,
                       double max_jump, StampJumpGuard* guard) {
  if (!std::isfinite(stamp)) {
    return Status(StatusCode::kNonFinite, std::string(sensor) + " stamp is not finite");
  }
  if (has_last && stamp < last) {
    return Status(StatusCode::kTimeBackwards,
                  std::string(sensor) + " stamp " + std::to_string(stamp) +
                      " s is before the previous frame (" + std::to_string(last) + " s)");
  }
  if (has_last) INTENTNAV_RETURN_IF_ERROR(guard->Check(stamp, last, max_jump, sensor));
  guard->Accepted();
  return Status::Ok();
}

Status CheckDetection(const target::Detection& d) {
  if (!std::isfinite(d.confidence) || d.confidence < 0.0 || d.confidence > 1.0) {
    return Status(StatusCode::kInvalidArgument, "detection confidence must be in [0, 1]");
  }
  if (d.x1 <= d.x0 || d.y1 <= d.y0 || d.x0 < 0 || d.y0 < 0) {
    return Status(StatusCode::kInvalidArgument, "detection box is empty or negative");
  }
  if (!d.mask.empty() && d.mask.size() != static_cast<std::size_t>(d.x1 - d.x0) * (d.y1 - d.y0)) {
    return Status(StatusCode::kSizeMismatch, "detection mask does not match its box");
  }
  return Status::Ok();
}

}  // namespace

MapIngest::MapIngest(const NavigatorOptions& o)
    : options_(o),
      poses_(o.pose_history),
      map_(o.map),
      depth_(o.depth),
      lidar_(o.lidar),
      camera_mount_(OpticalFrameOf(o.camera_mount.ToPose())),
      lidar_mount_(o.lidar_mount.ToPose()) {}

void MapIngest::Reset() {
  poses_ = PoseHistory(options_.pose_history);
  map_ = map::BevMap(options_.map);
  has_depth_ = has_lidar_ = has_rgb_ = has_detections_ = false;
  rgb_.release();
  depth_w_ = depth_h_ = 0;
  trajectory_.clear();
}

double MapIngest::agent_yaw() const { return YawOf(map_.agent_pose()); }

void MapIngest::RecordTrajectory(const Eigen::Vector2d& p) {
  if (!trajectory_.empty() &&
      (trajectory_.back() - p).norm() < options_.selection.trajectory_spacing)
    return;
  trajectory_.push_back(p);
  while (trajectory_.size() > options_.selection.trajectory_points) trajectory_.pop_front();
}

Status MapIngest::PushPose(double stamp, const Pose3& body_pose) {
  if (IsFinite(body_pose)) INTENTNAV_RETURN_IF_ERROR(CheckPosition(body_pose, "pose position"));
  INTENTNAV_RETURN_IF_ERROR(poses_.Push(stamp, body_pose));
  map_.UpdateAgent(body_pose);
  RecordTrajectory(body_pose.translation().head<2>());
  return Status::Ok();
}

Status MapIngest::PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats,
                            LatencyStats* latency) {
  INTENTNAV_RETURN_IF_ERROR(map::ValidateDepthImage(frame.image, frame.intrinsics));
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(frame.stamp, has_depth_, last_depth_stamp_, "depth",
                                            options_.pose_history.max_time_jump, &depth_jump_));
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(poses_.Lookup(frame.stamp, &body));
  Pose3 camera = body * camera_mount_;
  if (frame.has_camera_pose) {
    if (!IsFinite(frame.camera_pose)) {
      return Status(StatusCode::kNonFinite, "depth camera pose contains NaN or inf");
    }
    camera = frame.camera_pose;
    if ((camera.translation() - body.translation()).norm() > kMaxCameraOffset) {
      return Status(StatusCode::kInvalidArgument,
                    "depth camera pose is more than 50 m from the body pose at the frame stamp");
    }
  }
  const auto t0 = Clock::now();
  INTENTNAV_RETURN_IF_ERROR(
      depth_.Integrate(frame.image, frame.intrinsics, camera, body, &map_, stats));
  latency->Add(LatencyModule::kMapUpdate, MsSince(t0));
  KeepDepth(frame, camera);
  has_depth_ = true;
  last_depth_stamp_ = frame.stamp;
  return Status::Ok();
}

// Keeps the frame for localising detections. Only depth in the valid range
// (depth.min_range .. max_range, as for mapping) is kept: simulators and many sensors clamp
// what is beyond their range to the limit, and a far object's mask at the clamp distance
// would put the target short of where it is.
void MapIngest::KeepDepth(const DepthFrame& f, const Pose3& camera) {
  const int32_t w = f.image.width, h = f.image.height;
  const float lo = static_cast<float>(options_.depth.filter.min_range);
  const float hi = static_cast<float>(options_.depth.filter.max_range);
  const auto valid = [&](float z) { return std::isfinite(z) && z >= lo && z <= hi ? z : 0.f; };
  depth_m_.resize(static_cast<std::size_t>(w) * h);
  const std::size_t elem = f.image.encoding == map::DepthEncoding::kFloat32Metres ? 4 : 2;
  const std::size_t stride =
      f.image.stride_bytes ? f.image.stride_bytes : static_cast<std::size_t>(w) * elem;
  const auto* base = static_cast<const uint8_t*>(f.image.data);
  for (int32_t v = 0; v < h; ++v) {
    float* out = depth_m_.data() + static_cast<std::size_t>(v) * w;
    if (f.image.encoding == map::DepthEncoding::kFloat32Metres) {
      const auto* row = reinterpret_cast<const float*>(base + v * stride);
      for (int32_t u = 0; u < w; ++u) out[u] = valid(row[u]);
    } else {
      const auto* row = reinterpret_cast<const uint16_t*>(base + v * stride);
      for (int32_t u = 0; u < w; ++u) out[u] = valid(row[u] * 0.001f);
    }
  }
  depth_w_ = w;
  depth_h_ = h;
  depth_k_ = f.intrinsics;
  depth_camera_ = camera;
}

Status MapIngest::PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats,
                            LatencyStats* latency) {
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(frame.stamp, has_lidar_, last_lidar_stamp_, "LiDAR",
                                            options_.pose_history.max_time_jump, &lidar_jump_));
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(poses_.Lookup(frame.stamp, &body));
  const auto t0 = Clock::now();
  INTENTNAV_RETURN_IF_ERROR(lidar_.Integrate(frame.scan, body * lidar_mount_, body, &map_, stats));
  latency->Add(LatencyModule::kMapUpdate, MsSince(t0));
  has_lidar_ = true;
  last_lidar_stamp_ = frame.stamp;
  return Status::Ok();
}

Status MapIngest::CheckRgb(const RgbFrame& f) {
  if (f.data == nullptr) return Status(StatusCode::kNullArgument, "RGB data is NULL");
  if (f.width <= 0 || f.height <= 0 || f.width > kMaxImageSide || f.height > kMaxImageSide) {
    return Status(StatusCode::kSizeMismatch, "RGB size " + std::to_string(f.width) + "x" +
                                                 std::to_string(f.height) + " is outside 1..16384");
  }
  if (f.encoding != PixelEncoding::kRgb8 && f.encoding != PixelEncoding::kBgr8) {
    return Status(StatusCode::kUnsupportedEncoding, "RGB encoding must be RGB8 or BGR8");
  }
  const std::size_t packed = static_cast<std::size_t>(f.width) * 3;
  const std::size_t stride = f.stride_bytes ? f.stride_bytes : packed;
  INTENTNAV_RETURN_IF_ERROR(map::ValidateRowStride(stride, packed, "RGB"));
  const bool has_intrinsics = f.intrinsics.fx != 0.0 || f.intrinsics.fy != 0.0 ||
                              f.intrinsics.cx != 0.0 || f.intrinsics.cy != 0.0;
  if (!f.panorama && has_intrinsics) {
    INTENTNAV_RETURN_IF_ERROR(
        map::ValidatePlausibleIntrinsics(f.intrinsics, f.width, f.height, "RGB"));
  }
  if (f.panorama && f.width != 2 * f.height) {
    return Status(StatusCode::kSizeMismatch, "an equirectangular panorama must be 2:1");
  }
  return Status::Ok();
}

Status MapIngest::PushRgb(const RgbFrame& f) {
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(f.stamp, has_rgb_, last_rgb_stamp_, "RGB",
                                            options_.pose_history.max_time_jump, &rgb_jump_));
  const std::size_t stride =
      f.stride_bytes ? f.stride_bytes : static_cast<std::size_t>(f.width) * 3;
  // Wrap, then convert / reproject into a new buffer: the caller's memory is not kept.
  const cv::Mat wrapped(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.data), stride);
  cv::Mat view;
  if (f.panorama) {
    if (panorama_w_ != f.width || panorama_h_ != f.height) {
      PanoramaReprojector p;
      INTENTNAV_RETURN_IF_ERROR(p.Configure(f.width, f.height, options_.panorama));
      panorama_ = std::move(p);
      panorama_w_ = f.width;
      panorama_h_ = f.height;
    }
    INTENTNAV_RETURN_IF_ERROR(panorama_.Reproject(wrapped, &view));
  } else {
    view = wrapped;
  }
  cv::Mat rgb;
  if (f.encoding == PixelEncoding::kBgr8) {
    cv::cvtColor(view, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = view.clone();
  }
  rgb_ = std::move(rgb);
  if (f.panorama) {
    rgb_k_ = panorama_.intrinsics();
  } else if (f.intrinsics.fx > 0.0 && f.intrinsics.fy > 0.0) {
    rgb_k_ = f.intrinsics;
  } else {
    rgb_k_ = map::IntrinsicsFromHfov(f.width, f.height, options_.camera_hfov);
  }
  has_rgb_ = true;
  last_rgb_stamp_ = f.stamp;
  return Status::Ok();
}

Status MapIngest::LocateDetections(double stamp, bool has_goal,
                                   const std::vector<target::Detection>& dets,
                                   const target::ReachableFn& reachable,
                                   target::TargetVerifier* verifier, target::TargetEvent* event) {
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(stamp, has_detections_, last_detection_stamp_,
                                            "detection", options_.pose_history.max_time_jump,
                                            &detection_jump_));
  if (!has_goal) return Status(StatusCode::kNotReady, "no goal set");
  for (const target::Detection& d : dets) INTENTNAV_RETURN_IF_ERROR(CheckDetection(d));
  const double sync = options_.selection.detection_sync;
  const bool depth_in_sync = has_depth_ && std::abs(stamp - last_depth_stamp_) <= sync;
  // What localises the detections is checked before the pose, so a frame without depth
  // nearby is NOT_READY (as documented) even when its stamp also has no pose.
  if (!depth_in_sync && !has_lidar_) {
    return Status(StatusCode::kNotReady,
                  "no depth frame within " + std::to_string(sync) +
                      " s of the detections and no LiDAR map to ray cast in");
  }
  if (!depth_in_sync && !has_rgb_) {
    return Status(StatusCode::kNotReady, "no RGB frame for the detections");
  }
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(poses_.Lookup(stamp, &body));
  *event = target::TargetEvent::kNone;
  if (depth_in_sync) {
    if (depth_w_ > 0 && std::any_of(dets.begin(), dets.end(), [&](const target::Detection& d) {
          return d.x1 > depth_w_ || d.y1 > depth_h_;
        })) {
      return Status(StatusCode::kSizeMismatch, "detection box exceeds the depth image");
    }
    target::TargetFrame tf;
    tf.stamp = stamp;
    tf.depth = depth_m_.data();
    tf.width = depth_w_;
    tf.height = depth_h_;
    tf.intrinsics = depth_k_;
    tf.camera_pose = depth_camera_;
    tf.agent_pose = body;
    return verifier->Update(tf, dets, reachable, event);
  }
  // LiDAR-only robots (appendix D): the best matching box's bearing, ray cast in the map.
  target::RayCastFrame rf;
  rf.stamp = stamp;
  rf.width = rgb_.cols;
  rf.intrinsics = rgb_k_;
  rf.camera_pose = body * camera_mount_;
  rf.agent_pose = body;
  const target::RayCastFn locate = [&](double u, Eigen::Vector2d* hit) {
    bool found = false;
    const Status st =
        target::LocateByRayCast(map_, rf.intrinsics, rf.camera_pose, u, {}, hit, &found);
    return st.ok() && found;
  };
  return verifier->UpdateByRayCast(rf, dets, locate, reachable, event);
}

std::size_t MapIngest::frame_bytes() const {
  return trajectory_.size() * sizeof(Eigen::Vector2d) + poses_.size() * sizeof(StampedPose) +
         depth_m_.capacity() * sizeof(float) + rgb_.total() * rgb_.elemSize();
}

}  // namespace intentnav::runtime
