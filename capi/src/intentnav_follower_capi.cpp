// The C API of the waypoint follower: turns the navigator's update result and the robot's
// pose into a discrete action or a velocity command, following a planned path. Its errors
// are recorded on the navigator it was created from.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "capi_internal.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/runtime/waypoint_follower.h"
#include "output_buffer.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

namespace rt = intentnav::runtime;

// Actions and outcomes are the same values on both sides of the boundary.
static_assert(static_cast<int>(intentnav::planning::DiscreteAction::kStop) ==
                      INTENTNAV_ACTION_STOP &&
                  static_cast<int>(intentnav::planning::DiscreteAction::kMoveForward) ==
                      INTENTNAV_ACTION_MOVE_FORWARD &&
                  static_cast<int>(intentnav::planning::DiscreteAction::kTurnLeft) ==
                      INTENTNAV_ACTION_TURN_LEFT &&
                  static_cast<int>(intentnav::planning::DiscreteAction::kTurnRight) ==
                      INTENTNAV_ACTION_TURN_RIGHT,
              "pinned");
static_assert(static_cast<int>(rt::FollowOutcome::kMoving) == INTENTNAV_FOLLOW_MOVING &&
                  static_cast<int>(rt::FollowOutcome::kTurning) == INTENTNAV_FOLLOW_TURNING &&
                  static_cast<int>(rt::FollowOutcome::kStopped) == INTENTNAV_FOLLOW_STOPPED &&
                  static_cast<int>(rt::FollowOutcome::kUnreachable) == INTENTNAV_FOLLOW_UNREACHABLE,
              "pinned");

Status ToFollowerOptions(const intentnav_follower_options& o, rt::WaypointFollowerOptions* out) {
  const double reals[] = {o.lookahead,     o.turn_angle,   o.goal_tolerance, o.max_speed,
                          o.max_turn_rate, o.heading_gain, o.stuck_distance, o.sweep_turn_rate};
  if (!Finite(reals, 8)) {
    return Status(StatusCode::kNonFinite, "intentnav_follower_options contains NaN or inf");
  }
  const auto positive = [](double v, const char* name) {
    return v > 0.0 ? Status::Ok()
                   : Status(StatusCode::kInvalidArgument,
                            std::string("follower option ") + name + " must be > 0");
  };
  INTENTNAV_RETURN_IF_ERROR(positive(o.lookahead, "lookahead"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.goal_tolerance, "goal_tolerance"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.max_speed, "max_speed"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.max_turn_rate, "max_turn_rate"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.heading_gain, "heading_gain"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.sweep_turn_rate, "sweep_turn_rate"));
  if (!(o.turn_angle > 0.0 && o.turn_angle <= M_PI)) {
    return Status(StatusCode::kInvalidArgument, "follower option turn_angle must be in (0, pi]");
  }
  if (o.stuck_distance < 0.0) {
    return Status(StatusCode::kInvalidArgument, "follower option stuck_distance must be >= 0");
  }
  if (o.stuck_steps < 1 || o.replan_period < 1 || o.max_failed_plans < 1) {
    return Status(StatusCode::kInvalidArgument,
                  "follower options stuck_steps, replan_period and max_failed_plans must be >= 1");
  }
  rt::WaypointFollowerOptions w;
  w.follower.lookahead = o.lookahead;
  w.follower.turn_angle = o.turn_angle;
  w.follower.goal_tolerance = o.goal_tolerance;
  w.follower.max_speed = o.max_speed;
  w.follower.max_turn_rate = o.max_turn_rate;
  w.follower.heading_gain = o.heading_gain;
  w.follower.stuck_steps = o.stuck_steps;
  w.follower.stuck_distance = o.stuck_distance;
  w.replan_period = o.replan_period;
  w.max_failed_plans = o.max_failed_plans;
  w.sweep_turn_rate = o.sweep_turn_rate;
  *out = w;
  return Status::Ok();
}

}  // namespace

struct intentnav_follower {
  intentnav_navigator* handle = nullptr;  // errors are recorded here
  mutable std::mutex mutex;               // serialises calls on this follower
  std::unique_ptr<intentnav::runtime::WaypointFollower> follower;
};

namespace {

// Arguments shared by next_action and next_velocity.
intentnav_status FollowerInput(intentnav_follower* follower, const intentnav_update_result* update,
                               double x, double y, double yaw,
                               intentnav::runtime::UpdateResult* u) {
  if (update == nullptr) return Fail(follower->handle, StatusCode::kNullArgument, "update is NULL");
  if (const Status s = CheckStructSize(
          update, offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
          "intentnav_update_result");
      !s.ok()) {
    return Record(follower->handle, s);
  }
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
    return Fail(follower->handle, StatusCode::kNonFinite, "agent x, y or yaw is not finite");
  }
  return Record(follower->handle, FromUpdateResult(*update, u));
}

}  // namespace

#define INTENTNAV_REQUIRE_FOLLOWER(f) \
  if ((f) == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "follower is NULL")

extern "C" {

intentnav_status intentnav_follower_options_default(intentnav_follower_options* options) {
  INTENTNAV_CAPI_BEGIN
  if (options == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "options is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      nullptr, CheckStructSize(
                   options, offsetof(intentnav_follower_options, sweep_turn_rate) + sizeof(double),
                   "intentnav_follower_options"));
  const intentnav::runtime::WaypointFollowerOptions d;
  intentnav_follower_options v{};
  v.lookahead = d.follower.lookahead;
  v.turn_angle = d.follower.turn_angle;
  v.goal_tolerance = d.follower.goal_tolerance;
  v.max_speed = d.follower.max_speed;
  v.max_turn_rate = d.follower.max_turn_rate;
  v.heading_gain = d.follower.heading_gain;
  v.stuck_steps = d.follower.stuck_steps;
  v.stuck_distance = d.follower.stuck_distance;
  v.replan_period = d.replan_period;
  v.max_failed_plans = d.max_failed_plans;
  v.sweep_turn_rate = d.sweep_turn_rate;
  CopyOut(options, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(nullptr)
}

intentnav_status intentnav_follower_create(intentnav_navigator* navigator,
                                           const intentnav_follower_options* options,
                                           intentnav_follower** out) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (out == nullptr) return Fail(navigator, StatusCode::kNullArgument, "out is NULL");
  *out = nullptr;
  intentnav::runtime::WaypointFollowerOptions o;
  if (options != nullptr) {
    INTENTNAV_RECORD_IF_ERROR(
        navigator,
        CheckStructSize(options,
                        offsetof(intentnav_follower_options, sweep_turn_rate) + sizeof(double),
                        "intentnav_follower_options"));
    INTENTNAV_RECORD_IF_ERROR(navigator, ToFollowerOptions(*options, &o));
  }
  auto f = std::make_unique<intentnav_follower>();
  f->handle = navigator;
  f->follower = std::make_unique<intentnav::runtime::WaypointFollower>(navigator->nav.get(), o);
  *out = f.release();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

void intentnav_follower_destroy(intentnav_follower* follower) {
  try {
    delete follower;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

intentnav_status intentnav_follower_next_action(intentnav_follower* follower,
                                                const intentnav_update_result* update, double x,
                                                double y, double yaw, int32_t* action,
                                                int32_t* outcome) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  if (action == nullptr) return Fail(follower->handle, StatusCode::kNullArgument, "action is NULL");
  intentnav::runtime::UpdateResult u;
  if (const intentnav_status st = FollowerInput(follower, update, x, y, yaw, &u);
      st != INTENTNAV_OK) {
    return st;
  }
  std::lock_guard<std::mutex> lock(follower->mutex);
  intentnav::planning::DiscreteAction a = intentnav::planning::DiscreteAction::kStop;
  intentnav::runtime::FollowOutcome o = intentnav::runtime::FollowOutcome::kStopped;
  if (const Status s = follower->follower->NextAction(u, Eigen::Vector2d(x, y), yaw, &a, &o);
      !s.ok()) {
    return Record(follower->handle, s);
  }
  *action = static_cast<int32_t>(a);
  if (outcome) *outcome = static_cast<int32_t>(o);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

intentnav_status intentnav_follower_next_velocity(intentnav_follower* follower,
                                                  const intentnav_update_result* update, double x,
                                                  double y, double yaw, double* vx, double* vy,
                                                  double* wz, int32_t* outcome) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  if (vx == nullptr || vy == nullptr || wz == nullptr) {
    return Fail(follower->handle, StatusCode::kNullArgument, "vx, vy or wz is NULL");
  }
  intentnav::runtime::UpdateResult u;
  if (const intentnav_status st = FollowerInput(follower, update, x, y, yaw, &u);
      st != INTENTNAV_OK) {
    return st;
  }
  std::lock_guard<std::mutex> lock(follower->mutex);
  intentnav::planning::VelocityCommand c;
  intentnav::runtime::FollowOutcome o = intentnav::runtime::FollowOutcome::kStopped;
  if (const Status s = follower->follower->NextVelocity(u, Eigen::Vector2d(x, y), yaw, &c, &o);
      !s.ok()) {
    return Record(follower->handle, s);
  }
  *vx = c.vx;
  *vy = c.vy;
  *wz = c.wz;
  if (outcome) *outcome = static_cast<int32_t>(o);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

intentnav_status intentnav_follower_get_info(const intentnav_follower* follower,
                                             intentnav_follower_info* info) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  if (info == nullptr) return Fail(follower->handle, StatusCode::kNullArgument, "info is NULL");
  if (const Status s =
          CheckStructSize(info, offsetof(intentnav_follower_info, path_points) + sizeof(uint32_t),
                          "intentnav_follower_info");
      !s.ok()) {
    return Record(follower->handle, s);
  }
  const intentnav_follower* f = follower;
  std::lock_guard<std::mutex> lock(f->mutex);
  intentnav_follower_info v{};
  v.wants_new_decision = f->follower->wants_new_decision() ? 1 : 0;
  v.replans = f->follower->replans();
  v.stuck_events = f->follower->stuck_events();
  v.path_points = static_cast<uint32_t>(f->follower->path().size());
  CopyOut(info, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

intentnav_status intentnav_follower_reset(intentnav_follower* follower) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  std::lock_guard<std::mutex> lock(follower->mutex);
  follower->follower->Reset();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

}  // extern "C"
