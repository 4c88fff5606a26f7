#include "intentnav/target/target_verifier.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace intentnav::target {
namespace {

double Median(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

Eigen::Vector3d CoordinateMedian(const std::vector<Eigen::Vector3d>& pts) {
  std::vector<double> x, y, z;
  for (const auto& p : pts) {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
  }
  return Eigen::Vector3d(Median(x), Median(y), Median(z));
}

struct VoxelKey {
  int32_t x, y, z;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct VoxelHash {
  std::size_t operator()(const VoxelKey& k) const {
    return (static_cast<std::size_t>(k.x) * 73856093u) ^
           (static_cast<std::size_t>(k.y) * 19349663u) ^
           (static_cast<std::size_t>(k.z) * 83492791u);
  }
};

}  // namespace

Status TargetVerifier::SetGoal(const std::string& category) {
  if (category.empty()) return Status(StatusCode::kInvalidArgument, "goal category is empty");
  goal_ = category;
  Reset();
  return Status::Ok();
}

void TargetVerifier::Reset() {
  buffer_.clear();
  target_.reset();
}

bool TargetVerifier::Matches(const std::string& label) const {
  if (label == goal_) return true;
  const auto it = options_.aliases.find(goal_);
  return it != options_.aliases.end() &&
         std::find(it->second.begin(), it->second.end(), label) != it->second.end();
}

Eigen::Vector3d TargetVerifier::WaypointOf(const std::vector<Eigen::Vector3d>& c,
                                           const Eigen::Vector3d& agent) {
  const Eigen::Vector3d a = CoordinateMedian(c);
  std::vector<Eigen::Vector3d> sorted = c;
  const std::size_t k = std::min<std::size_t>(5, sorted.size());
  std::partial_sort(sorted.begin(), sorted.begin() + k, sorted.end(),
                    [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
                      return (p - agent).head<2>().squaredNorm() <
                             (q - agent).head<2>().squaredNorm();
                    });
  sorted.resize(k);
  const Eigen::Vector3d b = CoordinateMedian(sorted);
  return 0.7 * b + 0.3 * a;
}

bool TargetVerifier::ExpectedVisible(const TargetFrame& f, const Eigen::Vector3d& p) const {
  // Inside the frustum, with a depth return at its pixel that is not in front of it: no
  // return (a hole, or beyond the sensor's range) is no evidence that it could be seen.
  const Eigen::Vector3d c = f.camera_pose.inverse() * p;
  if (c.z() <= 0.1) return false;
  const double u = f.intrinsics.fx * c.x() / c.z() + f.intrinsics.cx;
  const double v = f.intrinsics.fy * c.y() / c.z() + f.intrinsics.cy;
  const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
  if (iu < 0 || iv < 0 || iu >= f.width || iv >= f.height) return false;
  const float d = f.depth[static_cast<std::size_t>(iv) * f.width + iu];
  return d > 0.0f && d >= c.z() - options_.occlusion_margin;
}

Status TargetVerifier::Localise(const TargetFrame& f, const Detection& det,
                                const ReachableFn& reachable,
                                std::optional<TargetHypothesis>* out) const {
  out->reset();
  // Back-project the mask's valid depth pixels to the world.
  const Eigen::Matrix3d r = f.camera_pose.linear();
  const Eigen::Vector3d t = f.camera_pose.translation();
  std::unordered_map<VoxelKey, std::pair<Eigen::Vector3d, int>, VoxelHash> voxels;
  const int w = det.x1 - det.x0;
  for (int v = std::max(0, det.y0); v < std::min(f.height, det.y1); ++v) {
    for (int u = std::max(0, det.x0); u < std::min(f.width, det.x1); ++u) {
      if (!det.mask.empty() && !det.mask[static_cast<std::size_t>(v - det.y0) * w + (u - det.x0)])
        continue;
      const float z = f.depth[static_cast<std::size_t>(v) * f.width + u];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      const Eigen::Vector3d pc((u - f.intrinsics.cx) / f.intrinsics.fx * z,
                               (v - f.intrinsics.cy) / f.intrinsics.fy * z, z);
      const Eigen::Vector3d pw = r * pc + t;
      const VoxelKey k{static_cast<int32_t>(std::floor(pw.x() / options_.voxel)),
                       static_cast<int32_t>(std::floor(pw.y() / options_.voxel)),
                       static_cast<int32_t>(std::floor(pw.z() / options_.voxel))};
      // try_emplace with an explicit zero: Eigen vectors are not zero-initialised.
      auto& slot = voxels.try_emplace(k, Eigen::Vector3d::Zero(), 0).first->second;
      slot.first += pw;
      ++slot.second;
    }
  }
  // Largest 26-connected component of the voxels (each voxel its mean point).
  std::unordered_map<VoxelKey, int, VoxelHash> label;
  std::vector<std::vector<Eigen::Vector3d>> components;
  for (const auto& [key, acc] : voxels) {
    if (label.count(key)) continue;
    components.emplace_back();
    std::vector<VoxelKey> stack{key};
    label[key] = static_cast<int>(components.size()) - 1;
    while (!stack.empty()) {
      const VoxelKey k = stack.back();
      stack.pop_back();
      const auto& a = voxels.at(k);
      components.back().push_back(a.first / a.second);
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const VoxelKey n{k.x + dx, k.y + dy, k.z + dz};
            if (voxels.count(n) && !label.count(n)) {
              label[n] = label[key];
              stack.push_back(n);
            }
          }
        }
      }
    }
  }
  const auto largest =
      std::max_element(components.begin(), components.end(),
                       [](const auto& a, const auto& b) { return a.size() < b.size(); });
  if (largest == components.end() ||
      static_cast<int>(largest->size()) < options_.min_component_voxels)
    return Status::Ok();
  const Eigen::Vector3d agent = f.agent_pose.translation();
  const Eigen::Vector3d p = WaypointOf(*largest, agent);
  if (p.z() < agent.z() - options_.max_below_agent) return Status::Ok();  // below the agent
  const std::optional<Eigen::Vector2d> found =
      NavigablePoint(p.head<2>(), agent.head<2>(), reachable);
  if (!found) return Status::Ok();
  *out = TargetHypothesis{p, *found, f.stamp, 0};
  return Status::Ok();
}

bool TargetVerifier::Approach(const Eigen::Vector2d& agent, const ReachableFn& reachable) {
  if (!target_) return false;
  const Eigen::Vector2d p = target_->object.head<2>();
  const std::optional<Eigen::Vector2d> q = NavigablePoint(p, agent, reachable);
  if (!q || (*q - p).norm() + options_.step > (target_->waypoint - p).norm()) return false;
  target_->waypoint = *q;
  return true;
}

std::optional<Eigen::Vector2d> TargetVerifier::NavigablePoint(const Eigen::Vector2d& p2,
                                                              const Eigen::Vector2d& a2,
                                                              const ReachableFn& reachable) const {
  // Retreat toward the agent, then radial rings, within the category's shift limit.
  const auto it = options_.category_max_shift.find(goal_);
  const double max_shift =
      it != options_.category_max_shift.end() ? it->second : options_.max_shift;
  const double to_agent = (a2 - p2).norm();
  for (double s = 0.0; s <= std::min(max_shift, to_agent) + 1e-9; s += options_.step) {
    const Eigen::Vector2d q = to_agent > 1e-9 ? p2 + (a2 - p2) * (s / to_agent) : p2;
    if (reachable(q.x(), q.y())) return q;
  }
  for (double ring = options_.step; ring <= max_shift + 1e-9; ring += options_.step) {
    const int n = std::max(8, static_cast<int>(std::ceil(2.0 * M_PI * ring / options_.step)));
    for (int k = 0; k < n; ++k) {
      const double ang = 2.0 * M_PI * k / n;
      const Eigen::Vector2d q = p2 + ring * Eigen::Vector2d(std::cos(ang), std::sin(ang));
      if (reachable(q.x(), q.y())) return q;
    }
  }
  return std::nullopt;
}

Status TargetVerifier::CheckFrame(double stamp, const Pose3& camera, const Pose3& agent,
                                  const map::PinholeIntrinsics& k) {
  if (!std::isfinite(stamp) || !IsFinite(camera) || !IsFinite(agent))
    return Status(StatusCode::kNonFinite, "frame stamp or poses are not finite");
  if (!(k.fx > 0) || !(k.fy > 0)) return Status(StatusCode::kInvalidArgument, "bad intrinsics");
  return Status::Ok();
}

Status TargetVerifier::CheckDetections(const std::vector<Detection>& detections) const {
  for (const Detection& d : detections) {
    if (!std::isfinite(d.confidence) || d.x1 < d.x0 || d.y1 < d.y0) {
      return Status(StatusCode::kInvalidArgument, "detection with a bad box or confidence");
    }
    if (!d.mask.empty() && d.mask.size() != static_cast<std::size_t>(d.x1 - d.x0) * (d.y1 - d.y0)) {
      return Status(StatusCode::kSizeMismatch, "detection mask does not match its box");
    }
  }
  return Status::Ok();
}

const Detection* TargetVerifier::Best(const std::vector<Detection>& detections) const {
  const Detection* best = nullptr;
  for (const Detection& d : detections) {
    if (d.confidence < options_.detection_threshold || !Matches(d.label)) continue;
    if (!best || d.confidence > best->confidence) best = &d;
  }
  return best;
}

bool TargetVerifier::Confirmed(int positive) {
  buffer_.push_back(positive);
  while (static_cast<int>(buffer_.size()) > options_.buffer_frames) buffer_.pop_front();
  int sum = 0;
  for (int b : buffer_) sum += b;
  return sum >= options_.min_positives && positive && !target_;
}

Status TargetVerifier::Update(const TargetFrame& f, const std::vector<Detection>& detections,
                              const ReachableFn& reachable, TargetEvent* event) {
  if (event) *event = TargetEvent::kNone;
  if (goal_.empty()) return Status(StatusCode::kNotReady, "no goal set");
  if (f.depth == nullptr || !reachable)
    return Status(StatusCode::kNullArgument, "depth or reachable query is NULL");
  if (f.width <= 0 || f.height <= 0)
    return Status(StatusCode::kSizeMismatch, "frame size must be positive");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f.stamp, f.camera_pose, f.agent_pose, f.intrinsics));
  INTENTNAV_RETURN_IF_ERROR(CheckDetections(detections));
  // Best matching proposal of this frame.
  const Detection* best = Best(detections);
  const int positive = best && best->confidence >= options_.acceptance_threshold ? 1 : 0;
  // Persistence of an accepted target: misses count only when it should have been seen.
  if (target_) {
    if (ExpectedVisible(f, target_->object)) target_->missed = positive ? 0 : target_->missed + 1;
    if (target_->missed >= options_.n_miss) {
      target_.reset();
      if (event) *event = TargetEvent::kRemoved;
    }
  }
  if (!Confirmed(positive)) return Status::Ok();
  std::optional<TargetHypothesis> h;
  INTENTNAV_RETURN_IF_ERROR(Localise(f, *best, reachable, &h));
  if (h) {
    target_ = h;
    if (event) *event = TargetEvent::kAccepted;
  }
  return Status::Ok();
}

Status TargetVerifier::UpdateByRayCast(const RayCastFrame& f,
                                       const std::vector<Detection>& detections,
                                       const RayCastFn& locate, const ReachableFn& reachable,
                                       TargetEvent* event) {
  if (event) *event = TargetEvent::kNone;
  if (goal_.empty()) return Status(StatusCode::kNotReady, "no goal set");
  if (!locate || !reachable)
    return Status(StatusCode::kNullArgument, "ray cast or reachable query is NULL");
  if (f.width <= 0) return Status(StatusCode::kSizeMismatch, "frame width must be positive");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f.stamp, f.camera_pose, f.agent_pose, f.intrinsics));
  INTENTNAV_RETURN_IF_ERROR(CheckDetections(detections));
  const Detection* best = Best(detections);
  const int positive = best && best->confidence >= options_.acceptance_threshold ? 1 : 0;
  if (target_) {
    // Expected visible: projects into the image and the ray along its column is not blocked
    // well before it.
    const Eigen::Vector3d pc = f.camera_pose.inverse() * target_->object;
    bool visible = false;
    if (pc.z() > 0.0) {
      const double u = f.intrinsics.fx * pc.x() / pc.z() + f.intrinsics.cx;
      Eigen::Vector2d hit;
      const Eigen::Vector2d cam = f.camera_pose.translation().head<2>();
      const double range = (target_->object.head<2>() - cam).norm();
      visible = u >= 0.0 && u < f.width &&
                (!locate(u, &hit) || (hit - cam).norm() >= range - options_.occlusion_margin);
    }
    if (visible) target_->missed = positive ? 0 : target_->missed + 1;
    if (target_->missed >= options_.n_miss) {
      target_.reset();
      if (event) *event = TargetEvent::kRemoved;
    }
  }
  if (!Confirmed(positive)) return Status::Ok();
  Eigen::Vector2d hit;
  if (!locate(0.5 * (best->x0 + best->x1), &hit)) return Status::Ok();
  const Eigen::Vector3d agent = f.agent_pose.translation();
  const std::optional<Eigen::Vector2d> found = NavigablePoint(hit, agent.head<2>(), reachable);
  if (!found) return Status::Ok();
  target_ = TargetHypothesis{Eigen::Vector3d(hit.x(), hit.y(), agent.z()), *found, f.stamp, 0};
  if (event) *event = TargetEvent::kAccepted;
  return Status::Ok();
}

}  // namespace intentnav::target
