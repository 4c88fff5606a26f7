#include "intentnav/can/base_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "intentnav/core/log.h"

namespace intentnav::can {

const char* SafetyStopName(SafetyStop stop) {
  switch (stop) {
    case SafetyStop::kNone:
      return "NONE";
    case SafetyStop::kEstop:
      return "ESTOP";
    case SafetyStop::kCommandStale:
      return "COMMAND_STALE";
    case SafetyStop::kPoseStale:
      return "POSE_STALE";
    case SafetyStop::kFeedbackStale:
      return "FEEDBACK_STALE";
    case SafetyStop::kDriverNotReady:
      return "DRIVER_NOT_READY";
    case SafetyStop::kIdle:
      return "IDLE";
  }
  return "UNKNOWN";
}

namespace {

bool Finite(const BodyTwist& t) {
  return std::isfinite(t.vx) && std::isfinite(t.vy) && std::isfinite(t.wz);
}

bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

double Slew(double from, double to, double rate, double dt) {
  const double step = rate * dt;
  return from + std::clamp(to - from, -step, step);
}

bool IsZero(const BodyTwist& t) { return t.vx == 0.0 && t.vy == 0.0 && t.wz == 0.0; }

bool IsStaleStop(SafetyStop s) {
  return s == SafetyStop::kCommandStale || s == SafetyStop::kPoseStale ||
         s == SafetyStop::kFeedbackStale;
}

}  // namespace

Status BaseController::ValidateOptions(const BaseControllerOptions& o) {
  const VelocityLimits& l = o.limits;
  const struct {
    const char* name;
    double value;
  } fields[] = {{"limits.max_vx", l.max_vx}, {"limits.max_vy", l.max_vy},
                {"limits.max_wz", l.max_wz}, {"limits.max_ax", l.max_ax},
                {"limits.max_ay", l.max_ay}, {"limits.max_aw", l.max_aw}};
  for (const auto& f : fields) {
    if (!NonNegativeFinite(f.value)) {
      return Status(StatusCode::kInvalidArgument,
                    std::string("base controller: ") + f.name + " must be finite and >= 0");
    }
  }
  if (!(o.command_rate > 0.0) || !std::isfinite(o.command_rate)) {
    return Status(StatusCode::kInvalidArgument, "base controller: command_rate must be > 0");
  }
  const struct {
    const char* name;
    double value;
  } timeouts[] = {{"command_timeout", o.command_timeout},
                  {"pose_timeout", o.pose_timeout},
                  {"feedback_timeout", o.feedback_timeout}};
  for (const auto& t : timeouts) {
    if (!(t.value > 0.0) || !std::isfinite(t.value)) {
      return Status(StatusCode::kInvalidArgument,
                    std::string("base controller: ") + t.name + " must be > 0");
    }
  }
  return Status::Ok();
}

BaseController::BaseController(BaseDriver* driver, const BaseControllerOptions& options)
    : driver_(driver), opt_(options) {
  // The base's own rate requirement wins over a slower configured rate.
  period_ = std::min(1.0 / opt_.command_rate, driver_->command_period());
}

Status BaseController::Create(BaseDriver* driver, const BaseControllerOptions& options,
                              std::unique_ptr<BaseController>* out) {
  if (driver == nullptr || out == nullptr) {
    return Status(StatusCode::kNullArgument, "base controller: driver and out must not be null");
  }
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions(options));
  out->reset(new BaseController(driver, options));
  return Status::Ok();
}

Status BaseController::CheckTime(double now, const char* what) const {
  if (!std::isfinite(now)) {
    return Status(StatusCode::kNonFinite,
                  std::string("base controller: ") + what + " time is not finite");
  }
  if (last_tick_ >= 0.0 && now < last_tick_) {
    return Status(StatusCode::kTimeBackwards,
                  std::string("base controller: ") + what + " time went backwards");
  }
  return Status::Ok();
}

Status BaseController::SetVelocity(const BodyTwist& twist, double now) {
  if (!Finite(twist)) return Status(StatusCode::kNonFinite, "base controller: twist not finite");
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now, "command"));
  if (navigator_ != nullptr) {
    return Status(StatusCode::kNotReady,
                  "base controller: following the navigator; velocity commands are refused");
  }
  status_.requested = twist;
  last_command_ = now;
  if (!estop_ && status_.driver.state != DriverState::kEstop) awaiting_new_command_ = false;
  return Status::Ok();
}

Status BaseController::FollowNavigator(runtime::Navigator* navigator) {
  if (navigator == nullptr) {
    return Status(StatusCode::kNullArgument, "base controller: navigator is null");
  }
  navigator_ = navigator;
  follower_ = std::make_unique<runtime::WaypointFollower>(navigator, opt_.follower);
  last_command_ = -1.0;
  last_pose_ = -1.0;
  return Status::Ok();
}

Status BaseController::SetUpdate(const runtime::UpdateResult& update, double now) {
  if (navigator_ == nullptr) {
    return Status(StatusCode::kNotReady, "base controller: FollowNavigator() was not called");
  }
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now, "update"));
  update_ = update;
  last_command_ = now;
  if (!estop_ && status_.driver.state != DriverState::kEstop) awaiting_new_command_ = false;
  return Status::Ok();
}

Status BaseController::SetPose(const Eigen::Vector2d& position, double yaw, double stamp) {
  if (!position.allFinite() || !std::isfinite(yaw)) {
    return Status(StatusCode::kNonFinite, "base controller: pose is not finite");
  }
  INTENTNAV_RETURN_IF_ERROR(CheckTime(stamp, "pose"));
  if (last_pose_ >= 0.0 && stamp < last_pose_) {
    return Status(StatusCode::kTimeBackwards, "base controller: pose stamp went backwards");
  }
  position_ = position;
  yaw_ = yaw;
  last_pose_ = stamp;
  return Status::Ok();
}

Status BaseController::Estop(bool engaged, double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now, "e-stop"));
  estop_ = engaged;
  if (!engaged) awaiting_new_command_ = true;  // resume only on a command after the release
  Log(engaged ? LogLevel::kWarn : LogLevel::kInfo,
      engaged ? "base controller: e-stop engaged" : "base controller: e-stop released");
  if (engaged) {
    SetStop(SafetyStop::kEstop, now);
    status_.commanded = {};
    Status s = driver_->SendStop(now);  // at once, not at the next tick
    if (!s.ok()) {
      ++status_.send_errors;
      status_.last_error = s.message();
    }
    return s;
  }
  return Status::Ok();
}

void BaseController::SetStop(SafetyStop stop, double now) {
  if (stop == status_.stop) return;
  if (IsStaleStop(stop) && !IsStaleStop(status_.stop)) {
    ++status_.watchdog_trips;
    status_.last_trip_time = now;
  }
  std::ostringstream os;
  os << "base controller: " << SafetyStopName(status_.stop) << " -> " << SafetyStopName(stop)
     << " at t=" << now;
  // Waiting for the base or a first command is normal; stale data and e-stops are not.
  const bool warn = IsStaleStop(stop) || stop == SafetyStop::kEstop;
  Log(warn ? LogLevel::kWarn : LogLevel::kInfo, os.str());
  status_.stop = stop;
}

void BaseController::AdvanceTimeline(double now) {
  // next = previous + period keeps the average rate exact however the ticks fall; a loop
  // that stalled for more than a period skips the missed slots instead of bursting.
  next_send_ = next_send_ < 0.0 ? now + period_ : next_send_ + period_;
  if (next_send_ <= now + 1e-9) next_send_ = now + period_;
}

BodyTwist BaseController::Limit(const BodyTwist& r, double dt) const {
  const VelocityLimits& l = opt_.limits;
  BodyTwist t{std::clamp(r.vx, -l.max_vx, l.max_vx), std::clamp(r.vy, -l.max_vy, l.max_vy),
              std::clamp(r.wz, -l.max_wz, l.max_wz)};
  const BodyTwist& prev = status_.commanded;
  t.vx = Slew(prev.vx, t.vx, l.max_ax, dt);
  t.vy = Slew(prev.vy, t.vy, l.max_ay, dt);
  t.wz = Slew(prev.wz, t.wz, l.max_aw, dt);
  return t;
}

Status BaseController::Tick(double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now, "tick"));
  last_tick_ = now;

  Status poll = driver_->Poll(now);
  if (!poll.ok()) status_.last_error = poll.message();
  status_.driver = driver_->status();
  if (status_.driver.state != last_driver_state_) {
    std::ostringstream os;
    os << "base controller: " << driver_->name() << " " << DriverStateName(last_driver_state_)
       << " -> " << DriverStateName(status_.driver.state);
    if (!status_.driver.fault.empty()) os << " (" << status_.driver.fault << ")";
    const bool bad = status_.driver.state == DriverState::kFault ||
                     status_.driver.state == DriverState::kEstop ||
                     status_.driver.state == DriverState::kOverridden;
    Log(bad ? LogLevel::kError : LogLevel::kInfo, os.str());
    last_driver_state_ = status_.driver.state;
  }
  // The base's own e-stop: once it is cleared, motion resumes only on a new command.
  if (status_.driver.state == DriverState::kEstop) awaiting_new_command_ = true;

  // Waypoint mode: the follower turns the latest update and pose into a twist.
  Status follow;
  if (navigator_ != nullptr && last_command_ >= 0.0 && last_pose_ >= 0.0) {
    planning::VelocityCommand cmd;
    follow = follower_->NextVelocity(update_, position_, yaw_, &cmd);
    if (follow.ok()) status_.requested = BodyTwist{cmd.vx, cmd.vy, cmd.wz};
    // A waypoint the follower gave up on (plans kept failing) is not offered again: the
    // navigator decides anew, as an integrator driving the follower itself would ask it to.
    const bool gave_up = follower_->wants_new_decision();
    if (gave_up && !decision_requested_) (void)navigator_->RequestDecision(true);
    decision_requested_ = gave_up;
  }

  // The first reason to stop wins; stale data means we no longer know what we are doing,
  // so the command drops to zero at once (the base's own ramp decelerates).
  SafetyStop stop = SafetyStop::kNone;
  const DriverFeedback& fb = status_.driver.feedback;
  if (estop_) {
    stop = SafetyStop::kEstop;
  } else if (status_.driver.state != DriverState::kReady) {
    stop = SafetyStop::kDriverNotReady;
  } else if (last_command_ < 0.0 || awaiting_new_command_) {
    stop = SafetyStop::kIdle;
  } else if (now - last_command_ > opt_.command_timeout) {
    stop = SafetyStop::kCommandStale;
  } else if (navigator_ != nullptr && (last_pose_ < 0.0 || now - last_pose_ > opt_.pose_timeout)) {
    stop = SafetyStop::kPoseStale;
  } else if (!fb.valid || now - fb.stamp > opt_.feedback_timeout) {
    stop = SafetyStop::kFeedbackStale;
  } else if (!follow.ok()) {
    stop = SafetyStop::kCommandStale;  // the follower could not produce a command
  }
  SetStop(stop, now);

  // A stop that begins now goes out at once, not at the next slot of the timeline.
  const bool stop_began = stop != SafetyStop::kNone && !IsZero(status_.commanded);
  const bool slot = now >= next_send_ - 1e-9;
  if (!slot && !stop_began) return poll;
  if (slot) AdvanceTimeline(now);
  Status sent;
  if (stop == SafetyStop::kNone) {
    // Acceleration limits apply between consecutive commands, whatever the tick rate.
    const BodyTwist t = Limit(status_.requested, last_send_ < 0.0 ? period_ : now - last_send_);
    sent = driver_->SendVelocity(t, now);
    if (sent.ok()) status_.commanded = t;
  } else {
    status_.commanded = {};
    sent = driver_->SendStop(now);
  }
  last_send_ = now;
  if (sent.ok()) {
    ++status_.commands_sent;
  } else {
    ++status_.send_errors;
    status_.last_error = sent.message();
  }
  if (!follow.ok()) return follow;
  return sent.ok() ? poll : sent;
}

}  // namespace intentnav::can
