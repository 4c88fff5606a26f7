#include "intentnav/can/agilex_base_driver.h"

#include <cmath>
#include <sstream>

#include "intentnav/core/log.h"

namespace intentnav::can {

using agilex::ControlMode;
using agilex::VehicleState;

AgilexBaseDriver::AgilexBaseDriver(FrameTransport* transport, const AgilexDriverOptions& options)
    : transport_(transport), opt_(options) {
  rx_.reserve(64);
}

Status AgilexBaseDriver::ValidateOptions(const AgilexDriverOptions& o) {
  if (!(o.enable_retry_period > 0.0) || !std::isfinite(o.enable_retry_period)) {
    return Status(StatusCode::kInvalidArgument, "agilex: enable_retry_period must be > 0");
  }
  if (o.lateral_sign != 1 && o.lateral_sign != -1) {
    return Status(StatusCode::kInvalidArgument, "agilex: lateral_sign must be +1 or -1");
  }
  if (!(o.odometry_track_width >= 0.0) || !std::isfinite(o.odometry_track_width)) {
    return Status(StatusCode::kInvalidArgument, "agilex: odometry_track_width must be >= 0");
  }
  if (!(o.odometry_max_wheel_speed > 0.0) || !std::isfinite(o.odometry_max_wheel_speed)) {
    return Status(StatusCode::kInvalidArgument, "agilex: odometry_max_wheel_speed must be > 0");
  }
  return Status::Ok();
}

Status AgilexBaseDriver::SendControlMode(bool can_mode, double now) {
  if (transport_ == nullptr) return Status(StatusCode::kNullArgument, "agilex: transport is null");
  INTENTNAV_RETURN_IF_ERROR(transport_->Send(agilex::EncodeControlMode(can_mode)));
  if (can_mode) {
    last_enable_sent_ = now;
    ++enable_requests_;
  }
  return Status::Ok();
}

Status AgilexBaseDriver::Enable(double now) {
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions(opt_));
  want_enabled_ = true;
  if (status_.state != DriverState::kReady) status_.state = DriverState::kEnabling;
  return SendControlMode(true, now);
}

Status AgilexBaseDriver::Disable(double now) {
  want_enabled_ = false;
  was_ready_ = false;
  latched_ = false;
  Status s = SendStop(now);
  Status m = SendControlMode(false, now);
  status_.state = DriverState::kDisconnected;
  return s.ok() ? m : s;
}

Status AgilexBaseDriver::SendVelocity(const BodyTwist& twist, double now) {
  (void)now;
  if (!std::isfinite(twist.vx) || !std::isfinite(twist.vy) || !std::isfinite(twist.wz)) {
    return Status(StatusCode::kNonFinite, "agilex: velocity command is not finite");
  }
  if (!opt_.omni && twist.vy != 0.0) {
    return Status(StatusCode::kInvalidArgument,
                  "agilex: lateral velocity on a non-omni base (set omni for a Scout Mini omni)");
  }
  if (status_.state != DriverState::kReady) {
    return Status(StatusCode::kNotReady,
                  std::string("agilex: base is ") + DriverStateName(status_.state) +
                      (status_.fault.empty() ? "" : " (" + status_.fault + ")"));
  }
  if (transport_ == nullptr) return Status(StatusCode::kNullArgument, "agilex: transport is null");
  CanFrame f;
  INTENTNAV_RETURN_IF_ERROR(
      agilex::EncodeMotion(twist.vx, twist.wz, opt_.lateral_sign * twist.vy, 0.0, &f));
  return transport_->Send(f);
}

Status AgilexBaseDriver::SendStop(double now) {
  (void)now;
  if (transport_ == nullptr) return Status(StatusCode::kNullArgument, "agilex: transport is null");
  CanFrame f;
  INTENTNAV_RETURN_IF_ERROR(agilex::EncodeMotion(0.0, 0.0, 0.0, 0.0, &f));
  return transport_->Send(f);
}

Status AgilexBaseDriver::ClearFault(double now) {
  if (transport_ == nullptr) return Status(StatusCode::kNullArgument, "agilex: transport is null");
  INTENTNAV_RETURN_IF_ERROR(transport_->Send(agilex::EncodeFaultClear()));
  latched_ = false;  // the next 0x211 reports what is still there
  // The next 0x211 decides; re-send the mode request so a base that dropped to standby
  // while faulted comes back without another Enable().
  if (want_enabled_) return SendControlMode(true, now);
  return Status::Ok();
}

namespace {
constexpr const char* kClearedOnBase = "; cleared on the base, latched until clear_fault";
}  // namespace

void AgilexBaseDriver::Latch(DriverState state, const std::string& why) {
  // While latched, a newer condition replaces the reason (the newest is what to act on).
  status_.state = state;
  status_.fault = why;
  latched_ = opt_.latch_faults;
  was_ready_ = false;
}

void AgilexBaseDriver::ApplyStatus(const agilex::SystemStatus& s, double now) {
  status_.fault_code = s.error_bits;
  const uint16_t faults = static_cast<uint16_t>(s.error_bits & opt_.fault_mask);
  auto bit_names = [](uint16_t bits) {
    std::ostringstream os;
    const auto names = agilex::ErrorBitNames(bits);
    for (std::size_t i = 0; i < names.size(); ++i) os << (i ? "," : "") << names[i];
    return os.str();
  };
  if (s.vehicle_state == VehicleState::kEstop) {
    Latch(DriverState::kEstop, "emergency stop engaged on the base");
  } else if (s.vehicle_state == VehicleState::kException || faults != 0) {
    const std::string bits = bit_names(s.error_bits ? s.error_bits : faults);
    Latch(DriverState::kFault, "base exception: " + (bits.empty() ? "no error bits" : bits));
  } else if (agilex::RcOverride(s)) {
    Latch(DriverState::kOverridden, "RC transmitter has control (CAN commands are ignored)");
  } else if (latched_) {
    // The base says all is well again, but a robot never starts moving by itself: the
    // state stays until ClearFault().
    if (status_.fault.find(kClearedOnBase) == std::string::npos) status_.fault += kClearedOnBase;
  } else if (s.control_mode == ControlMode::kCan) {
    if (want_enabled_) {
      status_.state = DriverState::kReady;
      status_.fault.clear();
      was_ready_ = true;
    }
  } else if (s.control_mode == ControlMode::kStandby) {
    if (want_enabled_) {
      // After power-up the base is in standby and ignores all but 0x421: a ready base
      // reporting standby was power-cycled. Re-request CAN mode at the retry period.
      if (was_ready_) {
        ++reenables_;
        was_ready_ = false;
        if (have_wheel_odometry_) {
          // A power cycle restarts the 0x311 counters at zero.
          have_wheel_odometry_ = false;
          RereferenceOdometry("agilex: base power-cycled; odometry re-referenced");
        }
      }
      status_.state = DriverState::kEnabling;
      status_.fault.clear();
      if (last_enable_sent_ < 0.0 || now - last_enable_sent_ >= opt_.enable_retry_period) {
        (void)SendControlMode(true, now);  // a failed send is retried at the next status
      }
    } else {
      status_.state = DriverState::kDisconnected;
    }
  } else {
    status_.state = DriverState::kOverridden;
    status_.fault =
        std::string("base is in ") + agilex::ControlModeName(s.control_mode) + " control mode";
  }
}

void AgilexBaseDriver::ApplyOdometry(const agilex::Odometry& o, double now) {
  if (opt_.odometry_track_width <= 0.0) return;
  if (have_wheel_odometry_) {
    const double dl = o.left - last_wheel_odometry_.left;
    const double dr = o.right - last_wheel_odometry_.right;
    // Farther than a wheel can go at the configured top speed since the previous frame
    // (plus two frame periods of slack for bus jitter): the counters restarted (power
    // cycle) or jumped. Re-reference instead of integrating a jump.
    const double reach = opt_.odometry_max_wheel_speed * (now - last_wheel_stamp_ + 0.04);
    if (std::fabs(dl) > reach || std::fabs(dr) > reach) {
      std::ostringstream os;
      os << "agilex: odometry counters stepped by (" << dl << ", " << dr
         << ") m, beyond what the wheels can travel; re-referenced";
      RereferenceOdometry(os.str());
    } else {
      (void)odometry_.IntegrateWheelDistances(dl, dr, opt_.odometry_track_width);
    }
  }
  have_wheel_odometry_ = true;
  last_wheel_odometry_ = o;
  last_wheel_stamp_ = now;
}

void AgilexBaseDriver::RereferenceOdometry(const std::string& why) {
  // The pose carries on from where it is; the next 0x311 frame is the new reference.
  ++status_.feedback.odometry_rereferences;
  Log(LogLevel::kWarn, why);
}

Status AgilexBaseDriver::Poll(double now) {
  if (transport_ == nullptr) return Status(StatusCode::kNullArgument, "agilex: transport is null");
  Status first_error;
  rx_.clear();
  Status rs = transport_->Receive(&rx_);
  if (!rs.ok()) first_error = rs;
  for (const CanFrame& f : rx_) {
    detector_.Observe(f);
    agilex::Feedback fb = raw_;
    agilex::DecodeResult result = agilex::DecodeResult::kIgnored;
    Status s = agilex::Decode(f, &fb, &result);
    if (!s.ok()) {
      ++status_.feedback.rejected;
      if (first_error.ok()) first_error = s;
      continue;
    }
    if (result != agilex::DecodeResult::kApplied) continue;
    ++status_.feedback.frames;
    status_.feedback.valid = true;
    status_.feedback.stamp = now;
    if (f.id == agilex::kSystemStatusId) ApplyStatus(fb.status, now);
    if (f.id == agilex::kMotionStateId) {
      const BodyTwist measured{fb.motion.linear, opt_.lateral_sign * fb.motion.lateral,
                               fb.motion.angular};
      if (opt_.odometry_track_width <= 0.0 && last_motion_stamp_ >= 0.0) {
        (void)odometry_.IntegrateTwist(status_.feedback.measured, now - last_motion_stamp_);
      }
      status_.feedback.measured = measured;
      last_motion_stamp_ = now;
    }
    if (f.id == agilex::kOdometryId) ApplyOdometry(fb.odometry, now);
    raw_ = fb;
  }
  status_.feedback.odometry = odometry_.pose();
  if (transport_->Health().state == BusState::kBusOff) {
    status_.state = DriverState::kFault;
    status_.fault = "CAN bus-off: " + transport_->Health().last_error;
    was_ready_ = false;
  }
  return first_error;
}

}  // namespace intentnav::can
