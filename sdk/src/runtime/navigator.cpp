#include "intentnav/runtime/navigator.h"

#include <cmath>
#include <string>

#include "intentnav/config/yaml_config.h"

namespace intentnav::runtime {

Navigator::Navigator(const NavigatorOptions& options)
    : options_(options),
      poses_(options.pose_history),
      map_(options.map),
      depth_(options.depth),
      lidar_(options.lidar),
      frontiers_(options.frontier) {
  camera_mount_ = OpticalFrameOf(options.camera_mount.ToPose());
  lidar_mount_ = options.lidar_mount.ToPose();
}

Status Navigator::Create(const NavigatorOptions& options, std::unique_ptr<Navigator>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "output navigator is NULL");
  INTENTNAV_RETURN_IF_ERROR(config::ValidateNavigatorOptions(options));
  out->reset(new Navigator(options));
  return Status::Ok();
}

namespace {

// Cell indices are int32; 1e6 m keeps every window computation far from overflow.
constexpr double kMaxAbsPosition = 1e6;
// A camera is mounted on the robot: farther than this from the body is a caller error.
constexpr double kMaxCameraOffset = 50.0;

Status CheckPosition(const Pose3& pose, const char* what) {
  if (pose.translation().cwiseAbs().maxCoeff() > kMaxAbsPosition) {
    return Status(StatusCode::kInvalidArgument,
                  std::string(what) + " is farther than 1e6 m from the origin");
  }
  return Status::Ok();
}

}  // namespace

Status Navigator::PushPose(double stamp, const Pose3& body_pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (IsFinite(body_pose)) INTENTNAV_RETURN_IF_ERROR(CheckPosition(body_pose, "pose position"));
  INTENTNAV_RETURN_IF_ERROR(poses_.Push(stamp, body_pose));
  map_.UpdateAgent(body_pose);
  return Status::Ok();
}

Status Navigator::CheckFrameStamp(double stamp, bool has_last, double last,
                                  const char* sensor) const {
  if (!std::isfinite(stamp)) {
    return Status(StatusCode::kNonFinite, std::string(sensor) + " stamp is not finite");
  }
  if (has_last && stamp < last) {
    return Status(StatusCode::kTimeBackwards,
                  std::string(sensor) + " stamp " + std::to_string(stamp) +
                      " s is before the previous frame (" + std::to_string(last) + " s)");
  }
  return Status::Ok();
}

Status Navigator::PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats) {
  std::lock_guard<std::mutex> lock(mutex_);
  INTENTNAV_RETURN_IF_ERROR(map::ValidateDepthImage(frame.image, frame.intrinsics));
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(frame.stamp, has_depth_, last_depth_stamp_, "depth"));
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
  INTENTNAV_RETURN_IF_ERROR(
      depth_.Integrate(frame.image, frame.intrinsics, camera, body, &map_, stats));
  has_depth_ = true;
  last_depth_stamp_ = frame.stamp;
  return Status::Ok();
}

Status Navigator::PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats) {
  std::lock_guard<std::mutex> lock(mutex_);
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(frame.stamp, has_lidar_, last_lidar_stamp_, "LiDAR"));
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(poses_.Lookup(frame.stamp, &body));
  INTENTNAV_RETURN_IF_ERROR(lidar_.Integrate(frame.scan, body * lidar_mount_, body, &map_, stats));
  has_lidar_ = true;
  last_lidar_stamp_ = frame.stamp;
  return Status::Ok();
}

map::CellRect Navigator::WindowLocked(MapWindow window) const {
  return window == MapWindow::kLocal ? map_.LocalWindow() : map_.GlobalWindow();
}

Status Navigator::Window(MapWindow window, map::CellRect* rect) const {
  if (rect == nullptr) return Status(StatusCode::kNullArgument, "window output is NULL");
  if (window != MapWindow::kLocal && window != MapWindow::kGlobal) {
    return Status(StatusCode::kInvalidArgument, "unknown map window");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!map_.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  *rect = WindowLocked(window);
  return Status::Ok();
}

Status Navigator::ReadLayer(MapWindow window, map::Layer layer, uint8_t* dst,
                            std::size_t stride) const {
  if (dst == nullptr) return Status(StatusCode::kNullArgument, "layer buffer is NULL");
  if (window != MapWindow::kLocal && window != MapWindow::kGlobal) {
    return Status(StatusCode::kInvalidArgument, "unknown map window");
  }
  if (static_cast<int>(layer) < 0 || static_cast<int>(layer) > 3) {
    return Status(StatusCode::kInvalidArgument, "unknown map layer");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!map_.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  const map::CellRect rect = WindowLocked(window);
  if (stride < static_cast<std::size_t>(rect.cols)) {
    return Status(StatusCode::kBufferTooSmall, "layer stride " + std::to_string(stride) +
                                                   " is below the window width " +
                                                   std::to_string(rect.cols));
  }
  map_.ReadLayer(rect, layer, dst, stride);
  return Status::Ok();
}

Status Navigator::ExtractFrontiers(std::vector<frontier::Frontier>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "frontier output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  if (!map_.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  return frontiers_.Extract(map_, WindowLocked(options_.frontier_window), out);
}

std::size_t Navigator::map_memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_.grid().memory_bytes();
}

}  // namespace intentnav::runtime
