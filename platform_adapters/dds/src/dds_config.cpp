#include "intentnav/dds/dds_config.h"

#include <cmath>

#include "intentnav/config/yaml_section.h"
#include "intentnav/dds/ros_names.h"
#include "intentnav/dds/unitree_api.h"

namespace intentnav::dds {
namespace {

using config::Section;

Status Invalid(const std::string& key, const std::string& rule) {
  return Status(StatusCode::kConfigInvalidValue, "'" + key + "': " + rule);
}

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

Status ParseDomain(Section& top, DomainOptions* o) {
  Section s = top.Sub("dds");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  INTENTNAV_RETURN_IF_ERROR(s.Get("domain_id", &o->domain_id));
  INTENTNAV_RETURN_IF_ERROR(s.Get("network_interface", &o->network_interface));
  INTENTNAV_RETURN_IF_ERROR(s.Get("allow_multicast", &o->allow_multicast));
  INTENTNAV_RETURN_IF_ERROR(s.GetStrings("peers", &o->peers));
  INTENTNAV_RETURN_IF_ERROR(s.Get("discovery_tag", &o->discovery_tag));
  return s.Finish();
}

Status ParseWaypoints(Section& top, Ros2WaypointPublisherOptions* o) {
  Section s = top.Sub("ros2_waypoints");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  INTENTNAV_RETURN_IF_ERROR(s.Get("waypoint_topic", &o->waypoint_topic));
  INTENTNAV_RETURN_IF_ERROR(s.Get("target_reached_topic", &o->target_reached_topic));
  INTENTNAV_RETURN_IF_ERROR(s.Get("frame_id", &o->frame_id));
  std::string type = o->target_reached_type == TargetReachedType::kBool ? "bool" : "point_stamped";
  INTENTNAV_RETURN_IF_ERROR(s.Get("target_reached_type", &type));
  if (type != "point_stamped" && type != "bool")
    return Invalid("ros2_waypoints.target_reached_type", "must be point_stamped or bool");
  o->target_reached_type =
      type == "bool" ? TargetReachedType::kBool : TargetReachedType::kPointStamped;
  INTENTNAV_RETURN_IF_ERROR(s.Get("depth", &o->depth));
  return s.Finish();
}

Status ParseOdometry(Section& top, Ros2OdometrySubscriberOptions* o) {
  Section s = top.Sub("ros2_odometry");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  INTENTNAV_RETURN_IF_ERROR(s.Get("topic", &o->topic));
  INTENTNAV_RETURN_IF_ERROR(s.Get("reliable", &o->reliable));
  INTENTNAV_RETURN_IF_ERROR(s.Get("depth", &o->depth));
  INTENTNAV_RETURN_IF_ERROR(s.Get("quaternion_norm_tolerance", &o->quaternion_norm_tolerance));
  return s.Finish();
}

Status ParseUnitree(Section& top, UnitreeOptions* o) {
  Section s = top.Sub("unitree");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  std::string robot = o->robot == UnitreeRobot::kG1 ? "g1" : "go2";
  INTENTNAV_RETURN_IF_ERROR(s.Get("robot", &robot));
  if (robot != "go2" && robot != "g1") return Invalid("unitree.robot", "must be go2 or g1");
  o->robot = robot == "g1" ? UnitreeRobot::kG1 : UnitreeRobot::kGo2;
  INTENTNAV_RETURN_IF_ERROR(s.Get("service", &o->service));
  INTENTNAV_RETURN_IF_ERROR(s.Get("rate_hz", &o->streamer.rate_hz));
  INTENTNAV_RETURN_IF_ERROR(s.Get("watchdog_s", &o->streamer.watchdog_s));
  INTENTNAV_RETURN_IF_ERROR(s.Get("max_vx", &o->streamer.max_vx));
  INTENTNAV_RETURN_IF_ERROR(s.Get("max_vy", &o->streamer.max_vy));
  INTENTNAV_RETURN_IF_ERROR(s.Get("max_wz", &o->streamer.max_wz));
  INTENTNAV_RETURN_IF_ERROR(s.Get("require_matched_reader", &o->require_matched_reader));
  INTENTNAV_RETURN_IF_ERROR(s.Get("request_timeout", &o->request_timeout));
  INTENTNAV_RETURN_IF_ERROR(s.Get("g1_velocity_duration", &o->g1_velocity_duration));
  return s.Finish();
}

Status Parse(const YAML::Node& root, DdsConfig* c) {
  Section top(root, "");
  INTENTNAV_RETURN_IF_ERROR(top.Check());
  INTENTNAV_RETURN_IF_ERROR(ParseDomain(top, &c->domain));
  INTENTNAV_RETURN_IF_ERROR(ParseWaypoints(top, &c->waypoints));
  INTENTNAV_RETURN_IF_ERROR(ParseOdometry(top, &c->odometry));
  INTENTNAV_RETURN_IF_ERROR(ParseUnitree(top, &c->unitree));
  return top.Finish();
}

Status CheckTopic(const std::string& key, const std::string& name) {
  std::string dds;
  const Status s = RosTopicToDds(name, &dds);
  return s.ok() ? s : Invalid(key, s.message());
}

Status CheckDepth(const std::string& key, uint32_t depth) {
  if (depth < 1 || depth > kMaxDepth) return Invalid(key, "must be in [1, 1000]");
  return Status::Ok();
}

}  // namespace

Status ValidateDdsConfig(const DdsConfig& c) {
  const Status d = ValidateDomainOptions(c.domain);
  if (!d.ok()) {
    // The messages start with the field's name: domain_id, network_interface, peer, ...
    return Status(StatusCode::kConfigInvalidValue, "'dds': " + d.message());
  }
  const Ros2WaypointPublisherOptions& w = c.waypoints;
  INTENTNAV_RETURN_IF_ERROR(CheckTopic("ros2_waypoints.waypoint_topic", w.waypoint_topic));
  INTENTNAV_RETURN_IF_ERROR(
      CheckTopic("ros2_waypoints.target_reached_topic", w.target_reached_topic));
  if (w.frame_id.empty()) return Invalid("ros2_waypoints.frame_id", "must not be empty");
  for (char ch : w.frame_id) {
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e)
      return Invalid("ros2_waypoints.frame_id", "must be printable ASCII");
  }
  INTENTNAV_RETURN_IF_ERROR(CheckDepth("ros2_waypoints.depth", w.depth));
  const Ros2OdometrySubscriberOptions& o = c.odometry;
  INTENTNAV_RETURN_IF_ERROR(CheckTopic("ros2_odometry.topic", o.topic));
  INTENTNAV_RETURN_IF_ERROR(CheckDepth("ros2_odometry.depth", o.depth));
  if (!PositiveFinite(o.quaternion_norm_tolerance) || o.quaternion_norm_tolerance >= 1.0)
    return Invalid("ros2_odometry.quaternion_norm_tolerance", "must be in (0, 1)");
  const UnitreeOptions& u = c.unitree;
  const Status sv = unitree::ValidateServiceName(u.service);
  if (!sv.ok()) return Invalid("unitree.service", sv.message());
  const MotionStreamerOptions& m = u.streamer;
  if (!PositiveFinite(m.rate_hz) || m.rate_hz > 1000.0)
    return Invalid("unitree.rate_hz", "must be in (0, 1000]");
  if (!PositiveFinite(m.watchdog_s)) return Invalid("unitree.watchdog_s", "must be > 0");
  if (!PositiveFinite(m.max_vx)) return Invalid("unitree.max_vx", "must be > 0");
  if (!PositiveFinite(m.max_vy)) return Invalid("unitree.max_vy", "must be > 0");
  if (!PositiveFinite(m.max_wz)) return Invalid("unitree.max_wz", "must be > 0");
  if (!PositiveFinite(u.request_timeout) || u.request_timeout > 60.0)
    return Invalid("unitree.request_timeout", "must be in (0, 60]");
  if (!PositiveFinite(u.g1_velocity_duration))
    return Invalid("unitree.g1_velocity_duration", "must be > 0");
  return Status::Ok();
}

Status ParseDdsConfig(const std::string& yaml_text, DdsConfig* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "DDS config output is NULL");
  YAML::Node root;
  INTENTNAV_RETURN_IF_ERROR(config::LoadSingleDocument(yaml_text, &root));
  DdsConfig parsed = *out;
  INTENTNAV_RETURN_IF_ERROR(Parse(root, &parsed));
  INTENTNAV_RETURN_IF_ERROR(ValidateDdsConfig(parsed));
  *out = std::move(parsed);
  return Status::Ok();
}

}  // namespace intentnav::dds
