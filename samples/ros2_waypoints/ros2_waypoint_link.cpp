#include "ros2_waypoint_link.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_publisher.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "intentnav/dds/ros2_waypoint_publisher.h"
#include "intentnav/dds/ros_conversions.h"
#include "intentnav/planning/geodesic_field.h"
#include "point_reader.h"

namespace intentnav::samples {
namespace {

double Elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Polls `done` until it holds or `bound` seconds of wall time passed; false on timeout.
template <typename F>
bool WaitBounded(double bound, F done) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    if (Elapsed(t0) >= bound) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return true;
}

map::CellIndex CellOf(const Eigen::Vector2d& p, double r) {
  return {static_cast<int32_t>(std::floor(-p.y() / r)),
          static_cast<int32_t>(std::floor(p.x() / r))};
}
Eigen::Vector2d CentreOf(map::CellIndex c, double r) {
  return {(c.col + 0.5) * r, -(c.row + 0.5) * r};
}

}  // namespace

// The simulated external local planner: what a CMU-stack robot does with /way_point.
class SimLocalPlanner {
 public:
  SimLocalPlanner(const sim::HouseWorld* world, const sim::MotionProfile& profile,
                  const LocalPlannerOptions& o)
      : world_(world), agent_(&world->grid()), profile_(profile), o_(o) {}

  void Reset(const sim::AgentState& start) {
    pose_ = start;
    has_goal_ = had_goal_ = false;
  }
  // New waypoint: snap it onto the navigable grid and compute the field toward it.
  // False when it cannot be reached from here.
  bool SetWaypoint(const Eigen::Vector2d& w) {
    const sim::WorldGrid& g = world_->grid();
    const double r = g.navigable.resolution;
    const map::CellIndex c = CellOf(w, r);
    const int32_t n = static_cast<int32_t>(std::ceil(o_.snap_radius / r));
    double best = 1e300;
    bool found = false;
    Eigen::Vector2d snapped = w;
    for (int32_t dr = -n; dr <= n; ++dr) {
      for (int32_t dc = -n; dc <= n; ++dc) {
        const Eigen::Vector2d p = CentreOf({c.row + dr, c.col + dc}, r);
        const double d = (p - w).norm();
        if (d < best && d <= o_.snap_radius && g.Navigable(p.x(), p.y())) {
          best = d;
          snapped = p;
          found = true;
        }
      }
    }
    has_goal_ = false;
    had_goal_ = true;
    if (!found) return false;
    planning::GeodesicField f(planning::NoCornerCutting());
    if (!f.ComputeFromWorld(g.navigable, {snapped}).ok()) return false;
    field_ = std::move(f);
    goal_ = g.Navigable(w.x(), w.y()) ? w : snapped;
    has_goal_ = had_goal_ = true;
    return true;
  }
  void ClearWaypoint() { has_goal_ = false; }

  // Twist toward the goal: follow the field downhill up to the look-ahead, keep the
  // farthest point in straight-line sight, steer at it.
  sim::BodyVelocity Command() const {
    sim::BodyVelocity v;
    if (!has_goal_) {
      if (o_.spin_without_waypoint && !had_goal_) v.wz = 0.5 * o_.max_turn_rate;
      return v;
    }
    const Eigen::Vector2d p = pose_.position;
    const double to_goal = (goal_ - p).norm();
    if (to_goal <= o_.arrive_distance) return v;
    const double r = field_.resolution();
    map::CellIndex cur = CellOf(p, r);
    double d = field_.DistanceAtCell(cur);
    if (!std::isfinite(d)) {  // on a cell edge: start from the best neighbour
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const map::CellIndex nb{cur.row + dr, cur.col + dc};
          const double dn = field_.DistanceAtCell(nb);
          if (dn < d) d = dn, cur = nb;
        }
    }
    Eigen::Vector2d aim = goal_;
    if (std::isfinite(d) && d > 0.0) {
      aim = CentreOf(cur, r);
      double walked = 0.0;
      while (walked < o_.lookahead && d > 0.0) {
        map::CellIndex next = cur;
        double dn = d;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const map::CellIndex nb{cur.row + dr, cur.col + dc};
            const double x = field_.DistanceAtCell(nb);
            if (x < dn) dn = x, next = nb;
          }
        if (next == cur) break;
        walked += d - dn;
        cur = next;
        d = dn;
        const Eigen::Vector2d c = d <= 0.0 ? goal_ : CentreOf(cur, r);
        if (!agent_.SegmentFree(p, c)) break;
        aim = c;
      }
    } else if (!std::isfinite(d)) {
      return v;  // no path from here: hold still
    }
    const Eigen::Vector2d delta = aim - p;
    if (delta.norm() < 1e-6) return v;
    const double e = std::remainder(std::atan2(delta.y(), delta.x()) - pose_.yaw, 2.0 * M_PI);
    const double max_wz = std::min(o_.max_turn_rate, profile_.max_wz);
    v.wz = std::clamp(o_.heading_gain * e, -max_wz, max_wz);
    if (std::fabs(e) < o_.turn_in_place) {
      const double remaining = std::isfinite(d) ? std::max(d, to_goal) : to_goal;
      const double vmax = std::min(o_.max_speed, profile_.max_vx);
      v.vx = std::min(vmax, 1.0 * remaining + 0.05) * std::cos(e);
    }
    return v;
  }
  // The robot moves exactly as the world moves it (same grid, same integrator).
  void Step(const sim::BodyVelocity& v, double dt) {
    (void)agent_.StepVelocity(profile_, v.vx, v.vy, v.wz, dt, &pose_);
  }
  const sim::AgentState& pose() const { return pose_; }

 private:
  const sim::HouseWorld* world_;
  sim::Agent agent_;
  sim::MotionProfile profile_;
  LocalPlannerOptions o_;
  sim::AgentState pose_;
  bool has_goal_ = false, had_goal_ = false;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  planning::GeodesicField field_{planning::NoCornerCutting()};
};

struct Ros2WaypointLink::Impl {
  Ros2WaypointLinkOptions options;
  // Host (SDK) side.
  dds::Participant host_participant;
  dds::Ros2WaypointPublisher waypoints;
  mutable dds::Ros2OdometrySubscriber odometry_in;
  bool published = false;
  Eigen::Vector2d last_waypoint = Eigen::Vector2d::Zero();
  uint64_t last_decision = 0;
  double last_publish = -1e300;
  bool reached_reported = false;
  // Planner (robot) side.
  dds::Participant planner_participant;
  PointReader waypoints_in, reached_in;
  dds::Ros2OdometryPublisher odometry_out;
  std::unique_ptr<SimLocalPlanner> planner;
  // Clock: stamps never go back across episodes.
  double base = 0.0, last = 0.0, last_odometry_stamp = -1.0;
  Ros2WaypointLinkStats episode;
  uint64_t waypoints_published0 = 0, waypoints_received0 = 0;
  bool has_planner_waypoint = false;
  Eigen::Vector2d planner_waypoint = Eigen::Vector2d::Zero();
  mutable uint64_t late = 0;
  mutable dds::OdometryStats odo0;

  Status PublishOdometry(double stamp) {
    dds::Odometry o;
    o.stamp = stamp;
    o.x = planner->pose().position.x();
    o.y = planner->pose().position.y();
    o.orientation = dds::YawToQuaternion(planner->pose().yaw);
    INTENTNAV_RETURN_IF_ERROR(odometry_out.Publish(o));
    last_odometry_stamp = stamp;
    ++episode.odometry_published;
    return Status::Ok();
  }
  // The SDK side takes odometry until it holds the newest published sample (bounded).
  bool TakeOdometry(dds::PlanarOdometry* out) const {
    bool ok = WaitBounded(options.delivery_wait_s, [&] {
      (void)odometry_in.Poll();
      dds::PlanarOdometry o;
      return odometry_in.Latest(&o).ok() && o.stamp >= last_odometry_stamp - 1e-9;
    });
    if (!ok) ++late;
    return odometry_in.Latest(out).ok();
  }
};

Ros2WaypointLink::Ros2WaypointLink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Ros2WaypointLink::~Ros2WaypointLink() = default;

Status Ros2WaypointLink::Create(const sim::HouseWorld* world, const sim::MotionProfile& profile,
                                const Ros2WaypointLinkOptions& options,
                                std::unique_ptr<Ros2WaypointLink>* out) {
  if (world == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "ros2 link: world or out is null");
  auto m = std::make_unique<Impl>();
  m->options = options;
  INTENTNAV_RETURN_IF_ERROR(m->planner_participant.Open(options.domain));
  INTENTNAV_RETURN_IF_ERROR(m->host_participant.Open(options.domain));
  INTENTNAV_RETURN_IF_ERROR(m->waypoints_in.Open(m->planner_participant, "/way_point"));
  INTENTNAV_RETURN_IF_ERROR(m->reached_in.Open(m->planner_participant, "/vlm_target_reached"));
  INTENTNAV_RETURN_IF_ERROR(m->odometry_out.Open(m->planner_participant, "/state_estimation"));
  INTENTNAV_RETURN_IF_ERROR(m->waypoints.Open(m->host_participant));
  INTENTNAV_RETURN_IF_ERROR(m->odometry_in.Open(m->host_participant));
  // Discovery (in-process, but asynchronous): both directions must match before the run.
  if (!WaitBounded(options.match_timeout_s, [&] {
        return m->waypoints.waypoint_matched_readers() > 0 &&
               m->waypoints.target_reached_matched_readers() > 0 &&
               m->odometry_out.matched_readers() > 0;
      })) {
    return Status(StatusCode::kTimeout, "ros2 link: publishers and subscribers did not match");
  }
  m->planner = std::make_unique<SimLocalPlanner>(world, profile, options.planner);
  out->reset(new Ros2WaypointLink(std::move(m)));
  return Status::Ok();
}

Status Ros2WaypointLink::Begin(const sim::AgentState& start, double now) {
  Impl& m = *impl_;
  m.base = m.last + 1.0 - now;
  m.last = m.base + now;
  m.published = false;
  m.last_decision = 0;
  m.last_publish = -1e300;
  m.reached_reported = false;
  m.episode = Ros2WaypointLinkStats{};
  m.waypoints_published0 = m.waypoints.waypoints_published();
  m.late = 0;
  (void)m.waypoints_in.TakeNewest(nullptr);  // nothing from the last episode
  (void)m.reached_in.TakeNewest(nullptr);
  m.waypoints_received0 = m.waypoints_in.received();
  m.has_planner_waypoint = false;
  m.planner->Reset(start);
  INTENTNAV_RETURN_IF_ERROR(m.PublishOdometry(m.last));
  dds::PlanarOdometry o;
  if (!m.TakeOdometry(&o) || o.stamp < m.last - 1e-9) {
    // The first sample after discovery may take longer than one tick.
    if (!WaitBounded(1.0, [&] { return m.TakeOdometry(&o) && o.stamp >= m.last - 1e-9; }))
      return Status(StatusCode::kTimeout, "ros2 link: the start odometry did not arrive");
  }
  m.odo0 = m.odometry_in.stats();
  m.late = 0;
  return Status::Ok();
}

Status Ros2WaypointLink::Control(const runtime::UpdateResult& u, bool, const sim::AgentState&,
                                 double now) {
  Impl& m = *impl_;
  const double t = m.base + now;
  m.last = std::max(m.last, t);
  if (u.has_waypoint && u.state != runtime::NavState::kStop &&
      u.state != runtime::NavState::kExhausted) {
    const bool changed = !m.published || u.decision != m.last_decision ||
                         (u.waypoint.position - m.last_waypoint).norm() > 0.05;
    if (changed || t - m.last_publish >= m.options.republish_s - 1e-9) {
      INTENTNAV_RETURN_IF_ERROR(
          m.waypoints.PublishWaypoint(u.waypoint.position.x(), u.waypoint.position.y(), 0.0, t));
      if (changed) ++m.episode.waypoint_changes;
      m.published = true;
      m.last_waypoint = u.waypoint.position;
      m.last_decision = u.decision;
      m.last_publish = t;
    }
  }
  if (u.state == runtime::NavState::kStop && !m.reached_reported) {
    INTENTNAV_RETURN_IF_ERROR(
        m.waypoints.PublishTargetReached(u.waypoint.position.x(), u.waypoint.position.y(), 0.0, t));
    ++m.episode.target_reached_published;
    m.reached_reported = true;
    // The planner must see it (the episode ends here).
    StampedPoint p;
    if (WaitBounded(0.5, [&] { return m.reached_in.TakeNewest(&p) > 0; })) {
      ++m.episode.target_reached_received;
      m.planner->ClearWaypoint();
    }
  }
  return Status::Ok();
}

Status Ros2WaypointLink::Advance(double now, double dt, sim::BodyVelocity* executed) {
  Impl& m = *impl_;
  const double t = m.base + now;
  // Newest /way_point; wait (bounded) for the one published this tick, if any.
  const uint64_t sent = m.waypoints.waypoints_published() - m.waypoints_published0;
  StampedPoint p;
  bool have = m.waypoints_in.TakeNewest(&p) > 0;
  if (m.waypoints_in.received() - m.waypoints_received0 < sent) {
    const bool in_time = WaitBounded(m.options.delivery_wait_s, [&] {
      if (m.waypoints_in.TakeNewest(&p) > 0) have = true;
      return m.waypoints_in.received() - m.waypoints_received0 >= sent;
    });
    if (!in_time) ++m.episode.late_deliveries;
  }
  m.episode.waypoints_received = m.waypoints_in.received() - m.waypoints_received0;
  if (have) {
    const Eigen::Vector2d w(p.x, p.y);
    if (!m.has_planner_waypoint || (w - m.planner_waypoint).norm() > 0.01) {
      if (!m.planner->SetWaypoint(w)) ++m.episode.unreachable_waypoints;
      m.planner_waypoint = w;
      m.has_planner_waypoint = true;
    }
  }
  *executed = m.planner->Command();
  m.planner->Step(*executed, dt);
  m.last = std::max(m.last, t + dt);
  return m.PublishOdometry(t + dt);
}

bool Ros2WaypointLink::PoseEstimate(sim::AgentState* pose) const {
  dds::PlanarOdometry o;
  if (!impl_->TakeOdometry(&o)) return false;
  pose->position = Eigen::Vector2d(o.x, o.y);
  pose->yaw = o.yaw;
  return true;
}

void Ros2WaypointLink::Blocked() { ++impl_->episode.blocked_ticks; }

Ros2WaypointLinkStats Ros2WaypointLink::stats() const {
  const Impl& m = *impl_;
  Ros2WaypointLinkStats s = m.episode;
  s.waypoints_published = m.waypoints.waypoints_published() - m.waypoints_published0;
  const dds::OdometryStats& o = m.odometry_in.stats();
  s.odometry_accepted = o.accepted - m.odo0.accepted;
  s.odometry_rejected =
      (o.rejected_non_finite + o.rejected_quaternion + o.rejected_time_backwards) -
      (m.odo0.rejected_non_finite + m.odo0.rejected_quaternion + m.odo0.rejected_time_backwards);
  s.late_deliveries += m.late;
  return s;
}

}  // namespace intentnav::samples
