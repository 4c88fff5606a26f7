// The simulated ROS 2 robot of the C API: a participant with /way_point and
// /vlm_target_reached readers and a /state_estimation writer, a local planner over the
// episode's house and the episode's agent as its body (intentnav_sim_episode_step_velocity).
#include <cstddef>
#include <memory>
#include <string>

#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_publisher.h"
#include "intentnav/dds/ros_conversions.h"
#include "intentnav/dds/ros_names.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/dds_robots/local_planner.h"
#include "intentnav/sim/dds_robots/point_reader.h"
#include "intentnav/sim/episodes/episode.h"
#include "sim_dds_capi_internal.h"

using intentnav::Status;
using intentnav::StatusCode;
namespace dds = intentnav::dds;
namespace dds_capi = intentnav::dds_capi;
namespace robots = intentnav::sim::dds_robots;
using namespace intentnav::sim_dds_capi;

struct intentnav_sim_ros2_robot {
  intentnav_sim_episode* episode = nullptr;
  std::unique_ptr<intentnav::sim::HouseWorld> world;
  std::unique_ptr<robots::LocalPlanner> planner;
  dds::Participant participant;
  robots::PointReader waypoints, reached;
  dds::Ros2OdometryPublisher odometry;
  std::string frame_id, child_frame_id;
  double max_speed = 0.0, max_turn_rate = 0.0;
  uint64_t target_reached_received = 0, odometry_published = 0, unreachable = 0;
  bool has_received = false;
  Eigen::Vector2d last_waypoint = Eigen::Vector2d::Zero();
  robots::PlannerTwist twist;
  double last_tick = -1.0;
};

namespace {

constexpr std::size_t kConfigV0 =
    offsetof(intentnav_sim_ros2_robot_config, spin_without_waypoint) + sizeof(int32_t);

Status CheckPositive(double v, const char* field) {
  if (!std::isfinite(v)) return Status(StatusCode::kNonFinite, std::string("config.") + field);
  if (v <= 0.0)
    return Status(StatusCode::kInvalidArgument, std::string("config.") + field + " must be > 0");
  return Status::Ok();
}

Status CheckConfig(const intentnav_sim_ros2_robot_config& c) {
  const char* topics[] = {c.waypoint_topic, c.target_reached_topic, c.odometry_topic};
  const char* names[] = {"waypoint_topic", "target_reached_topic", "odometry_topic"};
  for (int i = 0; i < 3; ++i) {
    INTENTNAV_RETURN_IF_ERROR(dds_capi::RequireString(topics[i], names[i]));
    std::string dds_name;
    if (Status s = dds::RosTopicToDds(topics[i], &dds_name); !s.ok())
      return Status(StatusCode::kInvalidArgument,
                    std::string("config.") + names[i] + ": " + s.message());
  }
  INTENTNAV_RETURN_IF_ERROR(dds_capi::RequireString(c.frame_id, "frame_id"));
  INTENTNAV_RETURN_IF_ERROR(dds_capi::RequireString(c.child_frame_id, "child_frame_id"));
  if (c.frame_id[0] == '\0')
    return Status(StatusCode::kInvalidArgument, "config.frame_id is empty");
  INTENTNAV_RETURN_IF_ERROR(CheckPositive(c.max_speed, "max_speed"));
  INTENTNAV_RETURN_IF_ERROR(CheckPositive(c.max_turn_rate, "max_turn_rate"));
  INTENTNAV_RETURN_IF_ERROR(CheckPositive(c.lookahead, "lookahead"));
  return CheckPositive(c.arrive_distance, "arrive_distance");
}

Status StateOf(const intentnav_sim_episode* e, intentnav_sim_state* s) {
  *s = intentnav_sim_state{};
  s->struct_size = sizeof *s;
  return FromSim(intentnav_sim_episode_get_state(e, s), "episode state");
}

Status PublishPose(intentnav_sim_ros2_robot* r, double stamp) {
  intentnav_sim_state s;
  INTENTNAV_RETURN_IF_ERROR(StateOf(r->episode, &s));
  dds::Odometry o;
  o.stamp = stamp;
  o.frame_id = r->frame_id;
  o.child_frame_id = r->child_frame_id;
  o.x = s.x;
  o.y = s.y;
  o.orientation = dds::YawToQuaternion(s.yaw);
  o.twist.vx = r->twist.vx;
  o.twist.wz = r->twist.wz;
  INTENTNAV_RETURN_IF_ERROR(r->odometry.Publish(o));
  ++r->odometry_published;
  return Status::Ok();
}

Status Create(const intentnav_sim_ros2_robot_config* c, intentnav_sim_episode* episode,
              uint32_t api_version, intentnav_sim_ros2_robot** out) {
  if (c == nullptr || episode == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "config, episode or out is NULL");
  *out = nullptr;
  INTENTNAV_RETURN_IF_ERROR(dds_capi::CheckVersion(api_version));
  INTENTNAV_RETURN_IF_ERROR(
      dds_capi::CheckStructSize(c, kConfigV0, "intentnav_sim_ros2_robot_config"));
  INTENTNAV_RETURN_IF_ERROR(CheckConfig(*c));
  dds::DomainOptions domain;
  INTENTNAV_RETURN_IF_ERROR(dds_capi::FromDomain(c->domain, &domain));
  intentnav_sim_episode_info info{};
  info.struct_size = sizeof info;
  INTENTNAV_RETURN_IF_ERROR(FromSim(intentnav_sim_episode_get_info(episode, &info), "episode"));
  auto r = std::make_unique<intentnav_sim_ros2_robot>();
  r->episode = episode;
  // The episode's house, regenerated from its seed with the episode's agent body: the same
  // navigable grid the episode moves the agent on.
  INTENTNAV_RETURN_IF_ERROR(intentnav::sim::HouseWorld::Create(
      info.house_seed, intentnav::sim::EpisodeOptions{}.body, &r->world));
  robots::LocalPlannerOptions po;
  po.max_speed = c->max_speed;
  po.max_turn_rate = c->max_turn_rate;
  po.lookahead = c->lookahead;
  po.arrive_distance = c->arrive_distance;
  po.spin_without_waypoint = c->spin_without_waypoint != 0;
  r->planner = std::make_unique<robots::LocalPlanner>(r->world->grid(), po);
  r->frame_id = c->frame_id;
  r->child_frame_id = c->child_frame_id;
  INTENTNAV_RETURN_IF_ERROR(r->participant.Open(domain));
  INTENTNAV_RETURN_IF_ERROR(r->waypoints.Open(r->participant, c->waypoint_topic));
  INTENTNAV_RETURN_IF_ERROR(r->reached.Open(r->participant, c->target_reached_topic));
  INTENTNAV_RETURN_IF_ERROR(r->odometry.Open(r->participant, c->odometry_topic));
  *out = r.release();
  return Status::Ok();
}

// Takes what arrived: the newest waypoint (a new one replans), any target reached.
void TakeSamples(intentnav_sim_ros2_robot* r) {
  robots::StampedPoint p;
  if (r->waypoints.TakeNewest(&p) > 0) {
    const Eigen::Vector2d w(p.x, p.y);
    if (!r->has_received || (w - r->last_waypoint).norm() > 0.01) {
      if (!r->planner->SetWaypoint(w)) ++r->unreachable;
      r->last_waypoint = w;
      r->has_received = true;
    }
  }
  const int reached = r->reached.TakeNewest(nullptr);
  if (reached > 0) {
    r->target_reached_received += static_cast<uint64_t>(reached);
    r->planner->ClearWaypoint();
  }
}

Status Tick(intentnav_sim_ros2_robot* r, double now) {
  INTENTNAV_RETURN_IF_ERROR(dds_capi::CheckNow(now, r->last_tick));
  intentnav_sim_state s;
  INTENTNAV_RETURN_IF_ERROR(StateOf(r->episode, &s));
  if (s.done) return Status(StatusCode::kNotReady, "the episode is done");
  const double dt = r->last_tick < 0.0 ? 0.0 : now - r->last_tick;
  if (dt > 10.0) return Status(StatusCode::kInvalidArgument, "more than 10 s since the last tick");
  TakeSamples(r);
  if (dt > 0.0) {
    // The twist of this interval from the pose at its start, held for the interval.
    r->twist = r->planner->Command(Eigen::Vector2d(s.x, s.y), s.yaw);
    INTENTNAV_RETURN_IF_ERROR(
        FromSim(intentnav_sim_episode_step_velocity(r->episode, r->twist.vx, 0.0, r->twist.wz, dt),
                "step_velocity"));
    intentnav_sim_state after;
    INTENTNAV_RETURN_IF_ERROR(StateOf(r->episode, &after));
    if (after.collided) r->planner->Blocked(Eigen::Vector2d(after.x, after.y), after.yaw);
  }
  r->last_tick = now;
  return PublishPose(r, now);
}

}  // namespace

void intentnav_sim_ros2_robot_config_init(intentnav_sim_ros2_robot_config* c) {
  if (c == nullptr) return;
  *c = intentnav_sim_ros2_robot_config{};
  c->struct_size = sizeof *c;
  dds_capi::InitDomain(&c->domain);
  c->waypoint_topic = "/way_point";
  c->target_reached_topic = "/vlm_target_reached";
  c->odometry_topic = "/state_estimation";
  c->frame_id = "map";
  c->child_frame_id = "sensor";
  const robots::LocalPlannerOptions po;
  c->max_speed = po.max_speed;
  c->max_turn_rate = po.max_turn_rate;
  c->lookahead = po.lookahead;
  c->arrive_distance = po.arrive_distance;
  c->spin_without_waypoint = po.spin_without_waypoint ? 1 : 0;
}

intentnav_status intentnav_sim_ros2_robot_create(const intentnav_sim_ros2_robot_config* config,
                                                 intentnav_sim_episode* episode,
                                                 uint32_t api_version,
                                                 intentnav_sim_ros2_robot** out) {
  return Guarded([&] { return Create(config, episode, api_version, out); });
}

void intentnav_sim_ros2_robot_destroy(intentnav_sim_ros2_robot* robot) {
  try {
    delete robot;
  } catch (...) {
  }
}

intentnav_status intentnav_sim_ros2_robot_wait_for_peers(intentnav_sim_ros2_robot* r,
                                                         double timeout_s) {
  return Guarded([&] {
    if (r == nullptr) return Status(StatusCode::kNullArgument, "robot is NULL");
    return WaitBounded(
        timeout_s, "a /way_point writer and a /state_estimation reader", [&](bool* ok) {
          *ok = r->waypoints.matched_writers() > 0 && r->odometry.matched_readers() > 0;
          return Status::Ok();
        });
  });
}

intentnav_status intentnav_sim_ros2_robot_wait_for_waypoints(intentnav_sim_ros2_robot* r,
                                                             uint64_t count, double timeout_s) {
  return Guarded([&] {
    if (r == nullptr) return Status(StatusCode::kNullArgument, "robot is NULL");
    return WaitBounded(timeout_s, "the waypoints", [&](bool* ok) {
      TakeSamples(r);  // applied now: the next tick drives toward the newest
      *ok = r->waypoints.received() >= count;
      return Status::Ok();
    });
  });
}

intentnav_status intentnav_sim_ros2_robot_tick(intentnav_sim_ros2_robot* r, double now) {
  return Guarded([&] {
    if (r == nullptr) return Status(StatusCode::kNullArgument, "robot is NULL");
    return Tick(r, now);
  });
}

intentnav_status intentnav_sim_ros2_robot_get_status(const intentnav_sim_ros2_robot* r,
                                                     intentnav_sim_ros2_robot_status* status) {
  return Guarded([&] {
    if (r == nullptr || status == nullptr)
      return Status(StatusCode::kNullArgument, "robot or status is NULL");
    INTENTNAV_RETURN_IF_ERROR(dds_capi::CheckStructSize(
        status, offsetof(intentnav_sim_ros2_robot_status, last_tick) + sizeof(double),
        "intentnav_sim_ros2_robot_status"));
    intentnav_sim_ros2_robot_status s{};
    s.waypoint_publishers = r->waypoints.matched_writers();
    s.odometry_subscribers = r->odometry.matched_readers();
    s.waypoints_received = r->waypoints.received();
    s.target_reached_received = r->target_reached_received;
    s.odometry_published = r->odometry_published;
    s.unreachable_waypoints = r->unreachable;
    s.has_waypoint = r->planner->has_waypoint() ? 1 : 0;
    s.waypoint_x = r->last_waypoint.x();
    s.waypoint_y = r->last_waypoint.y();
    s.vx = r->twist.vx;
    s.wz = r->twist.wz;
    s.last_tick = r->last_tick;
    dds_capi::CopyOut(status, s);
    return Status::Ok();
  });
}
