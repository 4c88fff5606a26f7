#include "intentnav/sim/can/simulated_agilex_base.h"

#include <algorithm>
#include <cmath>

namespace intentnav::can {

using agilex::ControlMode;
using agilex::VehicleState;

SimulatedAgilexBase::SimulatedAgilexBase(FrameTransport* transport,
                                         const SimulatedAgilexOptions& options)
    : transport_(transport), opt_(options) {
  rx_.reserve(64);
}

ControlMode SimulatedAgilexBase::control_mode() const {
  if (rc_override_) return ControlMode::kRc;  // an active transmitter wins over CAN
  return can_enabled_ ? ControlMode::kCan : ControlMode::kStandby;
}

agilex::SystemStatus SimulatedAgilexBase::system_status() const {
  agilex::SystemStatus s;
  s.vehicle_state = estop_             ? VehicleState::kEstop
                    : fault_bits_ != 0 ? VehicleState::kException
                                       : VehicleState::kNormal;
  s.control_mode = control_mode();
  s.battery_voltage = opt_.battery_voltage;
  s.error_bits = static_cast<uint16_t>((comm_lost_ ? agilex::kErrHighLevelComm : 0) | fault_bits_);
  s.counter = counter_;
  return s;
}

void SimulatedAgilexBase::PowerCycle() {
  can_enabled_ = false;
  comm_lost_ = false;
  fault_bits_ = 0;
  commanded_ = {};
  velocity_ = {};
  wheel_odom_ = {};
  counter_ = 0;
  next_feedback_ = -1.0;
}

double SimulatedAgilexBase::Slew(double current, double target, double max_rate, double dt) {
  const double step = max_rate * dt;
  return current + std::clamp(target - current, -step, step);
}

Status SimulatedAgilexBase::HandleFrame(const CanFrame& frame, double now) {
  if (frame.extended || frame.remote) return Status::Ok();  // not part of the protocol
  if (frame.id == agilex::kControlModeId) {
    bool can_mode = false;
    INTENTNAV_RETURN_IF_ERROR(agilex::DecodeControlMode(frame, &can_mode));
    can_enabled_ = can_mode;
    if (can_mode) {
      // Entering CAN mode arms the watchdog: the host has 500 ms to start commanding.
      last_command_time_ = now;
      comm_lost_ = false;
    } else {
      commanded_ = {};
    }
    return Status::Ok();
  }
  if (frame.id == agilex::kMotionCommandId) {
    // Standby ignores everything but 0x421, and an RC transmitter overrides CAN.
    if (!can_enabled_ || rc_override_) {
      ++ignored_commands_;
      return Status::Ok();
    }
    agilex::MotionState m;
    INTENTNAV_RETURN_IF_ERROR(agilex::DecodeMotionCommand(frame, &m));
    commanded_ = m;
    last_command_time_ = now;
    comm_lost_ = false;
    return Status::Ok();
  }
  if (frame.id == agilex::kFaultClearId) {
    comm_lost_ = false;  // clears the latched protection flag; the watchdog still runs
    fault_bits_ = 0;
    last_command_time_ = now;
  }
  return Status::Ok();  // brake, lights, motion mode: accepted, not simulated
}

Status SimulatedAgilexBase::Step(double now, double dt) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "simulated agilex: transport is null");
  }
  if (!std::isfinite(now) || !std::isfinite(dt) || dt < 0.0) {
    return Status(StatusCode::kInvalidArgument,
                  "simulated agilex: now and dt must be finite, dt >= 0");
  }
  if (last_now_ >= 0.0 && now < last_now_) {
    return Status(StatusCode::kTimeBackwards, "simulated agilex: time went backwards");
  }
  last_now_ = now;

  Status first_error;
  rx_.clear();
  Status rs = transport_->Receive(&rx_);
  if (!rs.ok()) first_error = rs;
  for (const CanFrame& f : rx_) {
    Status s = HandleFrame(f, now);
    if (!s.ok()) {
      ++rejected_frames_;
      last_error_ = s.message();
      if (first_error.ok()) first_error = s;
    }
  }

  // Communication protection: 500 ms without 0x111 in CAN mode -> speed 0, flag reported.
  if (can_enabled_ && !comm_lost_ && now - last_command_time_ > opt_.watchdog_timeout) {
    comm_lost_ = true;
    commanded_ = {};
  }

  const bool driving = can_enabled_ && !rc_override_ && !estop_ && !comm_lost_ && fault_bits_ == 0;
  if (estop_ || comm_lost_ || fault_bits_ != 0) {
    velocity_ = {};  // the chassis brakes hard on e-stop and communication loss
  } else {
    BodyTwist target;
    if (driving) {
      target.vx = std::clamp(commanded_.linear, -opt_.max_linear, opt_.max_linear);
      target.vy = std::clamp(commanded_.lateral, -opt_.max_lateral, opt_.max_lateral);
      target.wz = std::clamp(commanded_.angular, -opt_.max_angular, opt_.max_angular);
    }
    velocity_.vx = Slew(velocity_.vx, target.vx, opt_.max_linear_accel, dt);
    velocity_.vy = Slew(velocity_.vy, target.vy, opt_.max_lateral_accel, dt);
    velocity_.wz = Slew(velocity_.wz, target.wz, opt_.max_angular_accel, dt);
  }
  if (stall_next_) {
    velocity_.vx = velocity_.vy = 0.0;
    stall_next_ = false;
  }
  (void)odom_.IntegrateTwist(velocity_, dt);  // inputs are finite by construction
  wheel_odom_.left += (velocity_.vx - 0.5 * opt_.track_width * velocity_.wz) * dt;
  wheel_odom_.right += (velocity_.vx + 0.5 * opt_.track_width * velocity_.wz) * dt;

  if (next_feedback_ < 0.0 || now + 1e-9 >= next_feedback_) {
    agilex::MotionState m{velocity_.vx, velocity_.wz, velocity_.vy, commanded_.steering};
    CanFrame motion;
    Status s = agilex::EncodeMotionState(m, &motion);
    const CanFrame frames[] = {agilex::EncodeSystemStatus(system_status()), motion,
                               agilex::EncodeOdometry(wheel_odom_)};
    for (const CanFrame& f : frames) {
      if (s.ok()) s = transport_->Send(f);
    }
    if (!s.ok()) {
      last_error_ = s.message();
      if (first_error.ok()) first_error = s;
    }
    ++counter_;
    // Fixed cadence; if the caller stepped past several periods, resume from now (no burst).
    next_feedback_ = (next_feedback_ < 0.0 || now - next_feedback_ > opt_.feedback_period)
                         ? now + opt_.feedback_period
                         : next_feedback_ + opt_.feedback_period;
  }
  return first_error;
}

}  // namespace intentnav::can
