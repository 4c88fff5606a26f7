#include "intentnav/sim/closed_loop/sensor_feed.h"

#include <algorithm>
#include <chrono>

#include "intentnav/sim/closed_loop/closed_loop.h"

namespace intentnav::sim {
namespace {

target::Detection ToTargetDetection(const Detection& d) {
  target::Detection t;
  t.label = d.label;
  t.confidence = d.confidence;
  t.x0 = d.x0;
  t.y0 = d.y0;
  t.x1 = d.x1;
  t.y1 = d.y1;
  t.mask = d.mask;
  return t;
}

}  // namespace

Status FeedSensors(runtime::Navigator* nav, HouseWorld* world, const SimCamera& camera,
                   const map::PinholeIntrinsics& k, const DetectorOptions& detector,
                   const DepthNoiseOptions& depth_noise, const PoseNoiseOptions& pose_noise,
                   const AgentState& s, const std::optional<AgentState>& estimate, double t,
                   SensorFeed* feed, AgentState* believed, double* render_ms) {
  if (nav == nullptr || world == nullptr || feed == nullptr || believed == nullptr)
    return Status(StatusCode::kNullArgument, "sensor feed: null argument");
  const auto t0 = std::chrono::steady_clock::now();
  RenderedFrame& frame = feed->frame;
  const Pose3 true_camera = OpticalFrameOf(
      PoseFromXyzRpy(s.position.x(), s.position.y(), camera.mount_height, 0, 0, s.yaw));
  world->renderer()->Render(true_camera, k, camera.width, camera.height, camera.clip, &frame);
  ApplyDepthNoise(depth_noise, &feed->noise_rng, &frame);
  if (render_ms != nullptr) {
    *render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  // What the robot believes: its own estimate, else the truth (plus pose noise when on).
  PlanarPose est;
  if (estimate.has_value()) {
    est = PlanarPose{estimate->position.x(), estimate->position.y(), estimate->yaw};
  } else {
    est = AddPoseNoise(PlanarPose{s.position.x(), s.position.y(), s.yaw}, pose_noise,
                       &feed->noise_rng);
  }
  believed->position = Eigen::Vector2d(est.x, est.y);
  believed->yaw = est.yaw;
  const Pose3 body = PoseFromXyzRpy(est.x, est.y, 0.0, 0.0, 0.0, est.yaw);
  INTENTNAV_RETURN_IF_ERROR(nav->PushPose(t, body));
  runtime::DepthFrame df;
  df.stamp = t;
  df.image.data = frame.depth.data();
  df.image.width = frame.width;
  df.image.height = frame.height;
  df.image.encoding = map::DepthEncoding::kFloat32Metres;
  df.intrinsics = k;
  df.has_camera_pose = true;
  df.camera_pose = OpticalFrameOf(PoseFromXyzRpy(est.x, est.y, camera.mount_height, 0, 0, est.yaw));
  INTENTNAV_RETURN_IF_ERROR(nav->PushDepth(df));
  runtime::RgbFrame rf;
  rf.stamp = t;
  rf.data = frame.rgb.data();
  rf.width = frame.width;
  rf.height = frame.height;
  rf.encoding = runtime::PixelEncoding::kRgb8;
  INTENTNAV_RETURN_IF_ERROR(nav->PushRgb(rf));
  const std::vector<Detection> dets =
      SimulateDetections(frame, HouseObjectCategories(), t, detector, &feed->detector_rng);
  std::vector<target::Detection> td;
  td.reserve(dets.size());
  for (const Detection& d : dets) td.push_back(ToTargetDetection(d));
  return nav->PushDetections(t, td);
}

Status ExploredArea(const runtime::Navigator& nav, std::vector<uint8_t>* scratch, double* area) {
  if (scratch == nullptr || area == nullptr)
    return Status(StatusCode::kNullArgument, "explored area: null argument");
  map::CellRect rect;
  INTENTNAV_RETURN_IF_ERROR(nav.Window(runtime::MapWindow::kGlobal, &rect));
  scratch->resize(rect.area());
  INTENTNAV_RETURN_IF_ERROR(nav.ReadLayer(runtime::MapWindow::kGlobal, map::Layer::kExplored,
                                          scratch->data(), static_cast<std::size_t>(rect.cols)));
  const auto n =
      scratch->size() - static_cast<std::size_t>(std::count(scratch->begin(), scratch->end(), 0));
  const double r = nav.resolution();
  *area = static_cast<double>(n) * r * r;
  return Status::Ok();
}

}  // namespace intentnav::sim
