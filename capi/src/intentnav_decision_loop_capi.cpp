// The C API of the decision loop: the goal, reset, update (the latest decision, returned
// at once; selection runs on the worker thread), waiting for and requesting a decision,
// and the waypoint events. The update result converts both ways: out of update here, and
// back in from a caller for the follower and the base controller.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

#include "capi_internal.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"
#include "output_buffer.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

namespace rt = intentnav::runtime;

// Enum values are the same on both sides of the boundary.
static_assert(static_cast<int>(rt::NavState::kIdle) == INTENTNAV_STATE_IDLE, "pinned");
static_assert(static_cast<int>(rt::NavState::kSweeping) == INTENTNAV_STATE_SWEEPING, "pinned");
static_assert(static_cast<int>(rt::NavState::kDeciding) == INTENTNAV_STATE_DECIDING, "pinned");
static_assert(static_cast<int>(rt::NavState::kNavigating) == INTENTNAV_STATE_NAVIGATING, "pinned");
static_assert(static_cast<int>(rt::NavState::kStop) == INTENTNAV_STATE_STOP, "pinned");
static_assert(static_cast<int>(rt::NavState::kExhausted) == INTENTNAV_STATE_EXHAUSTED, "pinned");
static_assert(static_cast<int>(rt::Trigger::kNone) == INTENTNAV_TRIGGER_NONE, "pinned");
static_assert(static_cast<int>(rt::Trigger::kFirst) == INTENTNAV_TRIGGER_FIRST, "pinned");
static_assert(static_cast<int>(rt::Trigger::kReachedWaypoint) == INTENTNAV_TRIGGER_REACHED_WAYPOINT,
              "pinned");
static_assert(static_cast<int>(rt::Trigger::kPeriodic) == INTENTNAV_TRIGGER_PERIODIC, "pinned");
static_assert(static_cast<int>(rt::Trigger::kNewTarget) == INTENTNAV_TRIGGER_NEW_TARGET, "pinned");
static_assert(static_cast<int>(rt::Trigger::kRequested) == INTENTNAV_TRIGGER_REQUESTED, "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kNewWaypoint) == INTENTNAV_EVENT_NEW_WAYPOINT,
              "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kTargetAccepted) ==
                  INTENTNAV_EVENT_TARGET_ACCEPTED,
              "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kTargetLost) == INTENTNAV_EVENT_TARGET_LOST,
              "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kStop) == INTENTNAV_EVENT_STOP, "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kExhausted) == INTENTNAV_EVENT_EXHAUSTED,
              "pinned");

}  // namespace

namespace intentnav::capi {

// A caller's update result back to the C++ form (for the follower and the base controller).
Status FromUpdateResult(const intentnav_update_result& u, intentnav::runtime::UpdateResult* out) {
  if (u.state < INTENTNAV_STATE_IDLE || u.state > INTENTNAV_STATE_EXHAUSTED) {
    return Status(StatusCode::kInvalidArgument,
                  "update state " + std::to_string(u.state) + " is not IDLE..EXHAUSTED (0..5)");
  }
  if (u.trigger < INTENTNAV_TRIGGER_NONE || u.trigger > INTENTNAV_TRIGGER_REQUESTED) {
    return Status(StatusCode::kInvalidArgument,
                  "update trigger " + std::to_string(u.trigger) + " is not NONE..REQUESTED (0..5)");
  }
  if (u.has_waypoint && (!std::isfinite(u.waypoint_x) || !std::isfinite(u.waypoint_y))) {
    return Status(StatusCode::kNonFinite, "update waypoint contains NaN or inf");
  }
  intentnav::runtime::UpdateResult r;
  r.state = static_cast<intentnav::runtime::NavState>(u.state);
  r.has_waypoint = u.has_waypoint != 0;
  r.waypoint.position = Eigen::Vector2d(u.waypoint_x, u.waypoint_y);
  r.waypoint.is_target = u.is_target != 0;
  r.decision = u.decision;
  r.new_decision = u.new_decision != 0;
  r.trigger = static_cast<intentnav::runtime::Trigger>(u.trigger);
  r.candidates = u.candidate_count;
  *out = r;
  return Status::Ok();
}

}  // namespace intentnav::capi

extern "C" {

intentnav_status intentnav_navigator_set_goal(intentnav_navigator* navigator,
                                              const char* category) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (category == nullptr) return Fail(navigator, StatusCode::kNullArgument, "category is NULL");
  return Record(navigator, navigator->nav->SetGoal(category));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_reset(intentnav_navigator* navigator) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->Reset());
  std::lock_guard<std::mutex> lock(navigator->mutex);
  navigator->frontiers.clear();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_update(intentnav_navigator* navigator, double now,
                                            intentnav_update_result* result) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (result == nullptr) return Fail(navigator, StatusCode::kNullArgument, "result is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(result, offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
                      "intentnav_update_result"));
  if (!std::isfinite(now)) {
    return Fail(navigator, StatusCode::kNonFinite, "update time is not finite");
  }
  intentnav::runtime::UpdateResult r;
  const Status s = navigator->nav->Update(now, &r);
  if (s.ok() || s.code() == StatusCode::kSelectorFailed) {
    intentnav_update_result v{};
    v.state = static_cast<int32_t>(r.state);
    v.has_waypoint = r.has_waypoint ? 1 : 0;
    v.is_target = r.waypoint.is_target ? 1 : 0;
    v.waypoint_x = r.waypoint.position.x();
    v.waypoint_y = r.waypoint.position.y();
    v.decision = r.decision;
    v.new_decision = r.new_decision ? 1 : 0;
    v.trigger = static_cast<int32_t>(r.trigger);
    v.candidate_count = r.candidates;
    CopyOut(result, v);
  }
  return Record(navigator, s);
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_wait_for_decision(intentnav_navigator* navigator,
                                                       double timeout_s) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (!std::isfinite(timeout_s)) {
    return Fail(navigator, StatusCode::kNonFinite, "timeout is not finite");
  }
  if (timeout_s < 0.0) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "timeout " + std::to_string(timeout_s) + " s is negative");
  }
  return Record(navigator, navigator->nav->WaitForDecision(timeout_s));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_request_decision(intentnav_navigator* navigator,
                                                      int32_t blacklist_current) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  return Record(navigator, navigator->nav->RequestDecision(blacklist_current != 0));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_set_waypoint_callback(intentnav_navigator* navigator,
                                                           intentnav_waypoint_fn fn,
                                                           void* user_data) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  intentnav::runtime::WaypointCallback callback;
  if (fn != nullptr) {
    callback = [fn, user_data](const intentnav::runtime::WaypointEvent& e) {
      intentnav_waypoint_event v{};
      v.struct_size = sizeof(v);
      v.kind = static_cast<int32_t>(e.kind);
      v.stamp = e.stamp;
      v.x = e.waypoint.position.x();
      v.y = e.waypoint.position.y();
      v.is_target = e.waypoint.is_target ? 1 : 0;
      v.decision = e.decision;
      fn(&v, user_data);
    };
  }
  navigator->nav->SetWaypointCallback(std::move(callback));
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
