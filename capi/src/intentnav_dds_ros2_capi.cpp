// The C API of the ROS 2 adapters (intentnav_dds.h): the waypoint publisher
// (intentnav_ros2_waypoints) and the odometry subscriber (intentnav_ros2_odometry), each
// owning its participant; and the library's log callback.
#include "dds_capi_internal.h"

using namespace intentnav::dds_capi;

/* ---------------------------------------------------------------- waypoints ----------- */
struct intentnav_ros2_waypoints : HandleBase {
  dds::Participant participant;
  dds::Ros2WaypointPublisher publisher;
  uint64_t target_reached_published = 0;
  double last_x = 0.0, last_y = 0.0, last_z = 0.0;
  double last_stamp = -1.0, last_reached_stamp = -1.0;
  bool in_stop = false;        // publish_update: the last update was STOP
  uint64_t last_decision = 0;  // publish_update: decision of the last waypoint
};

namespace {

Status BuildWaypoints(const dds::DdsConfig& c, std::unique_ptr<intentnav_ros2_waypoints>* out) {
  auto w = std::make_unique<intentnav_ros2_waypoints>();
  INTENTNAV_RETURN_IF_ERROR(w->participant.Open(c.domain));
  INTENTNAV_RETURN_IF_ERROR(w->publisher.Open(w->participant, c.waypoints));
  *out = std::move(w);
  return Status::Ok();
}

Status PublishWaypoint(intentnav_ros2_waypoints* w, double x, double y, double z, double stamp) {
  INTENTNAV_RETURN_IF_ERROR(CheckStamp(stamp, w->last_stamp, "waypoint"));
  INTENTNAV_RETURN_IF_ERROR(w->publisher.PublishWaypoint(x, y, z, stamp));
  w->last_x = x;
  w->last_y = y;
  w->last_z = z;
  w->last_stamp = stamp;
  return Status::Ok();
}

Status PublishReached(intentnav_ros2_waypoints* w, double x, double y, double z, double stamp) {
  INTENTNAV_RETURN_IF_ERROR(CheckStamp(stamp, w->last_reached_stamp, "target-reached"));
  INTENTNAV_RETURN_IF_ERROR(w->publisher.PublishTargetReached(x, y, z, stamp));
  w->last_reached_stamp = stamp;
  ++w->target_reached_published;
  return Status::Ok();
}

Status PublishUpdate(intentnav_ros2_waypoints* w, const intentnav_update_result* u, double stamp,
                     int32_t* published) {
  if (published != nullptr) *published = 0;
  if (u == nullptr) return Status(StatusCode::kNullArgument, "update is NULL");
  INTENTNAV_RETURN_IF_ERROR(
      CheckStructSize(u, offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
                      "intentnav_update_result"));
  if (u->has_waypoint && (!std::isfinite(u->waypoint_x) || !std::isfinite(u->waypoint_y)))
    return Status(StatusCode::kNonFinite, "update waypoint is not finite");
  const bool stop = u->state == INTENTNAV_STATE_STOP;
  if (stop && !w->in_stop) {
    // The reached target: the update's waypoint, else the last one published.
    const double x = u->has_waypoint ? u->waypoint_x : w->last_x;
    const double y = u->has_waypoint ? u->waypoint_y : w->last_y;
    INTENTNAV_RETURN_IF_ERROR(PublishReached(w, x, y, 0.0, stamp));
    w->in_stop = true;
    if (published != nullptr) *published = 2;
    return Status::Ok();
  }
  w->in_stop = stop;
  if (stop || !u->has_waypoint) return Status::Ok();
  const bool changed = w->last_stamp < 0.0 || u->waypoint_x != w->last_x ||
                       u->waypoint_y != w->last_y || u->decision != w->last_decision;
  if (!changed) return Status::Ok();
  INTENTNAV_RETURN_IF_ERROR(PublishWaypoint(w, u->waypoint_x, u->waypoint_y, 0.0, stamp));
  w->last_decision = u->decision;
  if (published != nullptr) *published = 1;
  return Status::Ok();
}

Status WaypointsFromStruct(const intentnav_ros2_waypoints_config& c, dds::DdsConfig* out) {
  INTENTNAV_RETURN_IF_ERROR(RequireString(c.waypoint_topic, "waypoint_topic"));
  INTENTNAV_RETURN_IF_ERROR(RequireString(c.target_reached_topic, "target_reached_topic"));
  INTENTNAV_RETURN_IF_ERROR(RequireString(c.frame_id, "frame_id"));
  INTENTNAV_RETURN_IF_ERROR(FromDomain(c.domain, &out->domain));
  out->waypoints.waypoint_topic = c.waypoint_topic;
  out->waypoints.target_reached_topic = c.target_reached_topic;
  out->waypoints.frame_id = c.frame_id;
  if (c.target_reached_type != INTENTNAV_TARGET_REACHED_POINT_STAMPED &&
      c.target_reached_type != INTENTNAV_TARGET_REACHED_BOOL) {
    return Status(StatusCode::kInvalidArgument, "config.target_reached_type " +
                                                    std::to_string(c.target_reached_type) +
                                                    " is not POINT_STAMPED (0) or BOOL (1)");
  }
  out->waypoints.target_reached_type = c.target_reached_type == INTENTNAV_TARGET_REACHED_BOOL
                                           ? dds::TargetReachedType::kBool
                                           : dds::TargetReachedType::kPointStamped;
  out->waypoints.depth = c.depth;
  return AsArgument(dds::ValidateDdsConfig(*out));
}

}  // namespace

/* ---------------------------------------------------------------- odometry ------------ */
struct intentnav_ros2_odometry : HandleBase {
  dds::Participant participant;
  dds::Ros2OdometrySubscriber subscriber;
  int32_t last_rejection = INTENTNAV_OK;
  double last_pushed = -1.0;
  uint64_t poses_pushed = 0;
};

namespace {

Status BuildOdometry(const dds::DdsConfig& c, std::unique_ptr<intentnav_ros2_odometry>* out) {
  auto o = std::make_unique<intentnav_ros2_odometry>();
  INTENTNAV_RETURN_IF_ERROR(o->participant.Open(c.domain));
  INTENTNAV_RETURN_IF_ERROR(o->subscriber.Open(o->participant, c.odometry));
  *out = std::move(o);
  return Status::Ok();
}

Status OdometryFromStruct(const intentnav_ros2_odometry_config& c, dds::DdsConfig* out) {
  INTENTNAV_RETURN_IF_ERROR(RequireString(c.topic, "topic"));
  INTENTNAV_RETURN_IF_ERROR(FromDomain(c.domain, &out->domain));
  out->odometry.topic = c.topic;
  out->odometry.reliable = c.reliable != 0;
  out->odometry.depth = c.depth;
  out->odometry.quaternion_norm_tolerance = c.quaternion_norm_tolerance;
  return AsArgument(dds::ValidateDdsConfig(*out));
}

Status PollOdometry(intentnav_ros2_odometry* o, size_t* accepted) {
  std::size_t n = 0;
  const Status s = o->subscriber.Poll(&n);
  if (accepted != nullptr) *accepted = n;
  switch (s.code()) {
    case StatusCode::kOk:
      return Status::Ok();
    case StatusCode::kNonFinite:
    case StatusCode::kInvalidArgument:
    case StatusCode::kTimeBackwards:
      // Bad samples on the wire are counted, not failures of the call.
      o->last_rejection = static_cast<int32_t>(s.code());
      intentnav::Log(intentnav::LogLevel::kDebug, "odometry sample rejected: " + s.message());
      return Status::Ok();
    default:
      return s;
  }
}

void ToPose(const dds::PlanarOdometry& p, intentnav_pose* pose) {
  pose->stamp = p.stamp;
  pose->position[0] = p.x;
  pose->position[1] = p.y;
  pose->position[2] = p.z;
  pose->orientation[0] = p.orientation.w;
  pose->orientation[1] = p.orientation.x;
  pose->orientation[2] = p.orientation.y;
  pose->orientation[3] = p.orientation.z;
}

Status PushPose(intentnav_ros2_odometry* o, intentnav_navigator* navigator, int32_t* pushed) {
  if (pushed != nullptr) *pushed = 0;
  if (navigator == nullptr) return Status(StatusCode::kNullArgument, "navigator is NULL");
  INTENTNAV_RETURN_IF_ERROR(PollOdometry(o, nullptr));
  dds::PlanarOdometry p;
  INTENTNAV_RETURN_IF_ERROR(o->subscriber.Latest(&p));
  if (p.stamp <= o->last_pushed) return Status::Ok();
  intentnav_pose pose;
  std::memset(&pose, 0, sizeof pose);
  pose.struct_size = sizeof pose;
  ToPose(p, &pose);
  const intentnav_status s = intentnav_navigator_push_pose(navigator, &pose);
  if (s != INTENTNAV_OK) {
    return Status(static_cast<StatusCode>(s),
                  std::string("navigator refused the pose: ") + intentnav_last_error(navigator));
  }
  o->last_pushed = p.stamp;
  ++o->poses_pushed;
  if (pushed != nullptr) *pushed = 1;
  return Status::Ok();
}

}  // namespace

extern "C" {

intentnav_status intentnav_dds_set_log_callback(intentnav_log_fn fn, void* user_data,
                                                int32_t min_level) {
  return GuardedCreate([&] {
    if (min_level < INTENTNAV_LOG_DEBUG || min_level > INTENTNAV_LOG_ERROR) {
      return Status(StatusCode::kInvalidArgument, "log level " + std::to_string(min_level) +
                                                      " is outside DEBUG (0) .. ERROR (3)");
    }
    if (fn == nullptr) {
      intentnav::SetLogSink(nullptr, static_cast<intentnav::LogLevel>(min_level));
    } else {
      intentnav::SetLogSink(
          [fn, user_data](intentnav::LogLevel level, const std::string& message) {
            fn(static_cast<int32_t>(level),
               intentnav::config::Printable(message, kMaxMessageBytes).c_str(), user_data);
          },
          static_cast<intentnav::LogLevel>(min_level));
    }
    return Status::Ok();
  });
}

/* ---- waypoints */
void intentnav_ros2_waypoints_config_init(intentnav_ros2_waypoints_config* c) {
  if (c == nullptr) return;
  std::memset(c, 0, sizeof *c);
  c->struct_size = sizeof *c;
  InitDomain(&c->domain);
  const dds::Ros2WaypointPublisherOptions d;
  c->waypoint_topic = "/way_point";
  c->target_reached_topic = "/vlm_target_reached";
  c->frame_id = "map";
  c->target_reached_type = INTENTNAV_TARGET_REACHED_POINT_STAMPED;
  c->depth = d.depth;
}

intentnav_status intentnav_ros2_waypoints_create(const intentnav_ros2_waypoints_config* config,
                                                 uint32_t api_version,
                                                 intentnav_ros2_waypoints** out) {
  return CreateHandle(
      api_version, out,
      [&](dds::DdsConfig* c) {
        if (config == nullptr) return Status(StatusCode::kNullArgument, "config is NULL");
        INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
            config, offsetof(intentnav_ros2_waypoints_config, depth) + sizeof(uint32_t),
            "intentnav_ros2_waypoints_config"));
        return WaypointsFromStruct(*config, c);
      },
      BuildWaypoints);
}

intentnav_status intentnav_ros2_waypoints_create_from_yaml(const char* yaml_text,
                                                           uint32_t api_version,
                                                           intentnav_ros2_waypoints** out) {
  return CreateHandle(
      api_version, out, [&](dds::DdsConfig* c) { return ConfigFromYaml(yaml_text, c); },
      BuildWaypoints);
}

intentnav_status intentnav_ros2_waypoints_create_from_file(const char* path, uint32_t api_version,
                                                           intentnav_ros2_waypoints** out) {
  return CreateHandle(
      api_version, out, [&](dds::DdsConfig* c) { return ConfigFromFile(path, c); }, BuildWaypoints);
}

void intentnav_ros2_waypoints_destroy(intentnav_ros2_waypoints* w) {
  try {
    delete w;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

const char* intentnav_ros2_waypoints_last_error(const intentnav_ros2_waypoints* w) {
  return LastError(w);
}

intentnav_status intentnav_ros2_waypoints_publish(intentnav_ros2_waypoints* w, double x, double y,
                                                  double z, double stamp) {
  return Guarded(w, "waypoints", [&] { return PublishWaypoint(w, x, y, z, stamp); });
}

intentnav_status intentnav_ros2_waypoints_publish_target_reached(intentnav_ros2_waypoints* w,
                                                                 double x, double y, double z,
                                                                 double stamp) {
  return Guarded(w, "waypoints", [&] { return PublishReached(w, x, y, z, stamp); });
}

intentnav_status intentnav_ros2_waypoints_publish_update(intentnav_ros2_waypoints* w,
                                                         const intentnav_update_result* update,
                                                         double stamp, int32_t* published) {
  return Guarded(w, "waypoints", [&] { return PublishUpdate(w, update, stamp, published); });
}

intentnav_status intentnav_ros2_waypoints_get_status(const intentnav_ros2_waypoints* w,
                                                     intentnav_ros2_waypoints_status* out) {
  return Guarded(w, "waypoints", [&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "status is NULL");
    INTENTNAV_RETURN_IF_ERROR(
        CheckStructSize(out, offsetof(intentnav_ros2_waypoints_status, last_stamp) + sizeof(double),
                        "intentnav_ros2_waypoints_status"));
    intentnav_ros2_waypoints_status r;
    std::memset(&r, 0, sizeof r);
    r.waypoint_subscribers = w->publisher.waypoint_matched_readers();
    r.target_reached_subscribers = w->publisher.target_reached_matched_readers();
    r.waypoints_published = w->publisher.waypoints_published();
    r.target_reached_published = w->target_reached_published;
    r.last_x = w->last_x;
    r.last_y = w->last_y;
    r.last_z = w->last_z;
    r.last_stamp = w->last_stamp;
    CopyOut(out, r);
    return Status::Ok();
  });
}

/* ---- odometry */
void intentnav_ros2_odometry_config_init(intentnav_ros2_odometry_config* c) {
  if (c == nullptr) return;
  std::memset(c, 0, sizeof *c);
  c->struct_size = sizeof *c;
  InitDomain(&c->domain);
  const dds::Ros2OdometrySubscriberOptions d;
  c->topic = "/state_estimation";
  c->reliable = d.reliable ? 1 : 0;
  c->depth = d.depth;
  c->quaternion_norm_tolerance = d.quaternion_norm_tolerance;
}

intentnav_status intentnav_ros2_odometry_create(const intentnav_ros2_odometry_config* config,
                                                uint32_t api_version,
                                                intentnav_ros2_odometry** out) {
  return CreateHandle(
      api_version, out,
      [&](dds::DdsConfig* c) {
        if (config == nullptr) return Status(StatusCode::kNullArgument, "config is NULL");
        INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
            config,
            offsetof(intentnav_ros2_odometry_config, quaternion_norm_tolerance) + sizeof(double),
            "intentnav_ros2_odometry_config"));
        return OdometryFromStruct(*config, c);
      },
      BuildOdometry);
}

intentnav_status intentnav_ros2_odometry_create_from_yaml(const char* yaml_text,
                                                          uint32_t api_version,
                                                          intentnav_ros2_odometry** out) {
  return CreateHandle(
      api_version, out, [&](dds::DdsConfig* c) { return ConfigFromYaml(yaml_text, c); },
      BuildOdometry);
}

intentnav_status intentnav_ros2_odometry_create_from_file(const char* path, uint32_t api_version,
                                                          intentnav_ros2_odometry** out) {
  return CreateHandle(
      api_version, out, [&](dds::DdsConfig* c) { return ConfigFromFile(path, c); }, BuildOdometry);
}

void intentnav_ros2_odometry_destroy(intentnav_ros2_odometry* o) {
  try {
    delete o;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

const char* intentnav_ros2_odometry_last_error(const intentnav_ros2_odometry* o) {
  return LastError(o);
}

intentnav_status intentnav_ros2_odometry_poll(intentnav_ros2_odometry* o, size_t* accepted) {
  return Guarded(o, "odometry", [&] { return PollOdometry(o, accepted); });
}

intentnav_status intentnav_ros2_odometry_get_latest(const intentnav_ros2_odometry* o,
                                                    intentnav_ros2_odometry_sample* out) {
  return Guarded(o, "odometry", [&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "sample is NULL");
    INTENTNAV_RETURN_IF_ERROR(
        CheckStructSize(out, offsetof(intentnav_ros2_odometry_sample, angular) + 3 * sizeof(double),
                        "intentnav_ros2_odometry_sample"));
    dds::PlanarOdometry p;
    INTENTNAV_RETURN_IF_ERROR(o->subscriber.Latest(&p));
    intentnav_ros2_odometry_sample r;
    std::memset(&r, 0, sizeof r);
    intentnav_pose pose;
    ToPose(p, &pose);
    r.stamp = p.stamp;
    CopyText(r.frame_id, sizeof r.frame_id, intentnav::config::Printable(p.frame_id, 63));
    CopyText(r.child_frame_id, sizeof r.child_frame_id,
             intentnav::config::Printable(p.child_frame_id, 63));
    std::memcpy(r.position, pose.position, sizeof r.position);
    std::memcpy(r.orientation, pose.orientation, sizeof r.orientation);
    r.yaw = p.yaw;
    r.linear[0] = p.twist.vx;
    r.linear[1] = p.twist.vy;
    r.linear[2] = p.twist.vz;
    r.angular[0] = p.twist.wx;
    r.angular[1] = p.twist.wy;
    r.angular[2] = p.twist.wz;
    CopyOut(out, r);
    return Status::Ok();
  });
}

intentnav_status intentnav_ros2_odometry_get_pose(const intentnav_ros2_odometry* o,
                                                  intentnav_pose* out) {
  return Guarded(o, "odometry", [&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "pose is NULL");
    INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
        out, offsetof(intentnav_pose, orientation) + 4 * sizeof(double), "intentnav_pose"));
    dds::PlanarOdometry p;
    INTENTNAV_RETURN_IF_ERROR(o->subscriber.Latest(&p));
    intentnav_pose r;
    std::memset(&r, 0, sizeof r);
    ToPose(p, &r);
    CopyOut(out, r);
    return Status::Ok();
  });
}

intentnav_status intentnav_ros2_odometry_push_pose(intentnav_ros2_odometry* o,
                                                   intentnav_navigator* navigator,
                                                   int32_t* pushed) {
  return Guarded(o, "odometry", [&] { return PushPose(o, navigator, pushed); });
}

intentnav_status intentnav_ros2_odometry_get_status(const intentnav_ros2_odometry* o,
                                                    intentnav_ros2_odometry_status* out) {
  return Guarded(o, "odometry", [&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "status is NULL");
    INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
        out, offsetof(intentnav_ros2_odometry_status, poses_pushed) + sizeof(uint64_t),
        "intentnav_ros2_odometry_status"));
    const dds::OdometryStats& st = o->subscriber.stats();
    dds::PlanarOdometry p;
    const bool have = o->subscriber.Latest(&p).ok();
    intentnav_ros2_odometry_status r;
    std::memset(&r, 0, sizeof r);
    r.publishers = o->subscriber.matched_publishers();
    r.has_sample = have ? 1 : 0;
    r.received = st.received;
    r.accepted = st.accepted;
    r.rejected_non_finite = st.rejected_non_finite;
    r.rejected_quaternion = st.rejected_quaternion;
    r.rejected_time_backwards = st.rejected_time_backwards;
    r.unmatched_publications = st.unmatched_publications;
    r.last_rejection = o->last_rejection;
    r.last_stamp = have ? p.stamp : -1.0;
    r.poses_pushed = o->poses_pushed;
    CopyOut(out, r);
    return Status::Ok();
  });
}

}  // extern "C"
