#include "intentnav/can/agilex_protocol.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace intentnav::can::agilex {
namespace {

void PutU16(CanFrame* f, int at, uint16_t v) {
  f->data[at] = static_cast<uint8_t>(v >> 8);
  f->data[at + 1] = static_cast<uint8_t>(v & 0xFF);
}
void PutI16(CanFrame* f, int at, int16_t v) { PutU16(f, at, static_cast<uint16_t>(v)); }
void PutI32(CanFrame* f, int at, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) f->data[at + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
}
uint16_t GetU16(const CanFrame& f, int at) {
  return static_cast<uint16_t>((f.data[at] << 8) | f.data[at + 1]);
}
int16_t GetI16(const CanFrame& f, int at) { return static_cast<int16_t>(GetU16(f, at)); }
int32_t GetI32(const CanFrame& f, int at) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u = (u << 8) | f.data[at + i];
  return static_cast<int32_t>(u);
}

// Scales to the integer field and saturates; rounding (not truncation) keeps small commands
// such as 0.0005 m/s from being biased toward zero.
template <typename T>
T Saturate(double value_si, double scale) {
  const double v = std::round(value_si * scale);
  if (v >= static_cast<double>(std::numeric_limits<T>::max())) {
    return std::numeric_limits<T>::max();
  }
  if (v <= static_cast<double>(std::numeric_limits<T>::min())) {
    return std::numeric_limits<T>::min();
  }
  return static_cast<T>(v);
}

CanFrame MakeFrame(uint32_t id, uint8_t dlc) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

std::string Hex(uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03X", id);
  return buf;
}

// Common ID/format/DLC validation for all decoders.
Status CheckFrame(const CanFrame& f, uint32_t first_id, uint32_t last_id, uint8_t dlc,
                  const char* what) {
  if (f.extended || f.remote || f.id < first_id || f.id > last_id) {
    return Status(StatusCode::kInvalidArgument,
                  std::string("agilex: expected ") + what + " (" + Hex(first_id) +
                      (last_id != first_id ? "-" + Hex(last_id) : std::string()) +
                      ", standard data frame), got " + ToString(f));
  }
  if (f.dlc != dlc) {
    return Status(StatusCode::kSizeMismatch, std::string("agilex: ") + what + " needs DLC " +
                                                 std::to_string(dlc) + ", got " + ToString(f));
  }
  return Status::Ok();
}

Status CheckFinite(double v, const char* field) {
  if (!std::isfinite(v)) {
    return Status(StatusCode::kInvalidArgument, std::string("agilex: ") + field + " is not finite");
  }
  return Status::Ok();
}

Status EncodeMotionLike(uint32_t id, const MotionState& m, CanFrame* frame) {
  if (frame == nullptr) return Status(StatusCode::kNullArgument, "agilex: frame is null");
  INTENTNAV_RETURN_IF_ERROR(CheckFinite(m.linear, "linear velocity"));
  INTENTNAV_RETURN_IF_ERROR(CheckFinite(m.angular, "angular velocity"));
  INTENTNAV_RETURN_IF_ERROR(CheckFinite(m.lateral, "lateral velocity"));
  INTENTNAV_RETURN_IF_ERROR(CheckFinite(m.steering, "steering angle"));
  CanFrame f = MakeFrame(id, 8);
  PutI16(&f, 0, Saturate<int16_t>(m.linear, 1000.0));    // mm/s
  PutI16(&f, 2, Saturate<int16_t>(m.angular, 1000.0));   // 0.001 rad/s
  PutI16(&f, 4, Saturate<int16_t>(m.lateral, 1000.0));   // mm/s
  PutI16(&f, 6, Saturate<int16_t>(m.steering, 1000.0));  // 0.001 rad
  *frame = f;
  return Status::Ok();
}

Status DecodeMotionLike(const CanFrame& f, uint32_t id, const char* what, MotionState* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "agilex: output is null");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, id, id, 8, what));
  out->linear = GetI16(f, 0) / 1000.0;
  out->angular = GetI16(f, 2) / 1000.0;
  out->lateral = GetI16(f, 4) / 1000.0;
  out->steering = GetI16(f, 6) / 1000.0;
  return Status::Ok();
}

}  // namespace

Status EncodeMotion(double linear, double angular, double lateral, double steering,
                    CanFrame* frame) {
  return EncodeMotion(MotionState{linear, angular, lateral, steering}, frame);
}

Status EncodeMotion(const MotionState& motion, CanFrame* frame) {
  return EncodeMotionLike(kMotionCommandId, motion, frame);
}

CanFrame EncodeControlMode(bool can_mode) {
  CanFrame f = MakeFrame(kControlModeId, 1);
  f.data[0] = can_mode ? 0x01 : 0x00;
  return f;
}

CanFrame EncodeFaultClear() {
  // Byte 0 = 0 clears all faults on the documented firmware; DLC 1 keeps it minimal.
  return MakeFrame(kFaultClearId, 1);
}

CanFrame EncodeBrake(bool lock) {
  CanFrame f = MakeFrame(kBrakeId, 1);
  f.data[0] = lock ? 0x01 : 0x00;
  return f;
}

CanFrame EncodeSystemStatus(const SystemStatus& s) {
  CanFrame f = MakeFrame(kSystemStatusId, 8);
  f.data[0] = static_cast<uint8_t>(s.vehicle_state);
  f.data[1] = static_cast<uint8_t>(s.control_mode);
  const double v = std::isfinite(s.battery_voltage) ? s.battery_voltage : 0.0;
  PutU16(&f, 2, Saturate<uint16_t>(v, 10.0));  // 0.1 V
  PutU16(&f, 4, s.error_bits);
  f.data[7] = s.counter;
  return f;
}

Status EncodeMotionState(const MotionState& motion, CanFrame* frame) {
  return EncodeMotionLike(kMotionStateId, motion, frame);
}

CanFrame EncodeOdometry(const Odometry& o) {
  CanFrame f = MakeFrame(kOdometryId, 8);
  PutI32(&f, 0, Saturate<int32_t>(std::isfinite(o.left) ? o.left : 0.0, 1000.0));
  PutI32(&f, 4, Saturate<int32_t>(std::isfinite(o.right) ? o.right : 0.0, 1000.0));
  return f;
}

Status EncodeActuatorHighSpeed(const ActuatorHighSpeed& a, CanFrame* frame) {
  if (frame == nullptr) return Status(StatusCode::kNullArgument, "agilex: frame is null");
  if (a.motor < 1 || a.motor > kMaxActuators) {
    return Status(StatusCode::kInvalidArgument,
                  "agilex: actuator index " + std::to_string(a.motor) + " not in 1..8");
  }
  INTENTNAV_RETURN_IF_ERROR(CheckFinite(a.current, "actuator current"));
  CanFrame f = MakeFrame(kActuatorHighSpeedFirstId + static_cast<uint32_t>(a.motor - 1), 8);
  PutI16(&f, 0, Saturate<int16_t>(a.rpm, 1.0));
  PutI16(&f, 2, Saturate<int16_t>(a.current, 10.0));  // 0.1 A
  PutI32(&f, 4, a.pulses);
  *frame = f;
  return Status::Ok();
}

Status DecodeMotionCommand(const CanFrame& frame, MotionState* out) {
  return DecodeMotionLike(frame, kMotionCommandId, "motion command", out);
}

Status DecodeControlMode(const CanFrame& f, bool* can_mode) {
  if (can_mode == nullptr) return Status(StatusCode::kNullArgument, "agilex: output is null");
  if (f.extended || f.remote || f.id != kControlModeId) {
    return Status(StatusCode::kInvalidArgument,
                  "agilex: expected control mode (0x421), got " + ToString(f));
  }
  if (f.dlc < 1) {
    return Status(StatusCode::kSizeMismatch,
                  "agilex: control mode needs DLC >= 1, got " + ToString(f));
  }
  if (f.data[0] > 1) {
    return Status(StatusCode::kInvalidArgument,
                  "agilex: control mode byte 0 must be 0 or 1, got " + ToString(f));
  }
  *can_mode = f.data[0] == 1;
  return Status::Ok();
}

Status DecodeSystemStatus(const CanFrame& f, SystemStatus* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "agilex: output is null");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, kSystemStatusId, kSystemStatusId, 8, "system status"));
  if (f.data[0] > 2) {
    return Status(StatusCode::kInvalidArgument,
                  "agilex: system status vehicle state " + std::to_string(f.data[0]) +
                      " unknown (0 normal, 1 e-stop, 2 exception): " + ToString(f));
  }
  if (f.data[1] > 3) {
    return Status(StatusCode::kInvalidArgument,
                  "agilex: system status control mode " + std::to_string(f.data[1]) +
                      " unknown (0 standby, 1 CAN, 2 UART, 3 RC): " + ToString(f));
  }
  out->vehicle_state = static_cast<VehicleState>(f.data[0]);
  out->control_mode = static_cast<ControlMode>(f.data[1]);
  out->battery_voltage = GetU16(f, 2) / 10.0;
  out->error_bits = GetU16(f, 4);
  out->counter = f.data[7];
  return Status::Ok();
}

Status DecodeMotionState(const CanFrame& frame, MotionState* out) {
  return DecodeMotionLike(frame, kMotionStateId, "motion state", out);
}

Status DecodeOdometry(const CanFrame& f, Odometry* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "agilex: output is null");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, kOdometryId, kOdometryId, 8, "odometry"));
  out->left = GetI32(f, 0) / 1000.0;
  out->right = GetI32(f, 4) / 1000.0;
  return Status::Ok();
}

Status DecodeActuatorHighSpeed(const CanFrame& f, ActuatorHighSpeed* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "agilex: output is null");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, kActuatorHighSpeedFirstId, kActuatorHighSpeedLastId, 8,
                                       "actuator high-speed feedback"));
  out->motor = static_cast<int>(f.id - kActuatorHighSpeedFirstId) + 1;
  out->rpm = GetI16(f, 0);
  out->current = GetI16(f, 2) / 10.0;
  out->pulses = GetI32(f, 4);
  return Status::Ok();
}

Status Decode(const CanFrame& frame, Feedback* fb, DecodeResult* result) {
  if (fb == nullptr) return Status(StatusCode::kNullArgument, "agilex: feedback is null");
  if (result != nullptr) *result = DecodeResult::kIgnored;
  // Decode into temporaries so a malformed frame never half-updates the feedback.
  if (!frame.extended && !frame.remote) {
    if (frame.id == kSystemStatusId) {
      SystemStatus s;
      INTENTNAV_RETURN_IF_ERROR(DecodeSystemStatus(frame, &s));
      fb->status = s;
      fb->has_status = true;
    } else if (frame.id == kMotionStateId) {
      MotionState m;
      INTENTNAV_RETURN_IF_ERROR(DecodeMotionState(frame, &m));
      fb->motion = m;
      fb->has_motion = true;
    } else if (frame.id == kOdometryId) {
      Odometry o;
      INTENTNAV_RETURN_IF_ERROR(DecodeOdometry(frame, &o));
      fb->odometry = o;
      fb->has_odometry = true;
    } else if (frame.id >= kActuatorHighSpeedFirstId && frame.id <= kActuatorHighSpeedLastId) {
      ActuatorHighSpeed a;
      INTENTNAV_RETURN_IF_ERROR(DecodeActuatorHighSpeed(frame, &a));
      fb->actuators[static_cast<std::size_t>(a.motor - 1)] = a;
      fb->has_actuator[static_cast<std::size_t>(a.motor - 1)] = true;
    } else {
      return Status::Ok();  // not ours (lights, RC state, other nodes): ignored
    }
    if (result != nullptr) *result = DecodeResult::kApplied;
  }
  return Status::Ok();
}

bool RcOverride(const SystemStatus& status) { return status.control_mode == ControlMode::kRc; }

std::vector<std::string> ErrorBitNames(uint16_t bits) {
  static const struct {
    uint16_t mask;
    const char* name;
  } kNames[] = {
      {kErrBatteryFault, "battery_fault"},
      {kErrBatteryWarning, "battery_warning"},
      {kErrRcLoss, "rc_loss"},
      {kErrMotor1Comm, "motor1_comm"},
      {kErrMotor2Comm, "motor2_comm"},
      {kErrMotor3Comm, "motor3_comm"},
      {kErrMotor4Comm, "motor4_comm"},
      {kErrMotorDriver, "motor_driver"},
      {kErrHighLevelComm, "high_level_comm"},
  };
  std::vector<std::string> names;
  uint16_t known = 0;
  for (const auto& n : kNames) {
    known |= n.mask;
    if (bits & n.mask) names.emplace_back(n.name);
  }
  // Model-specific bits are still reported, by value, so nothing is silently dropped.
  for (int b = 0; b < 16; ++b) {
    const auto m = static_cast<uint16_t>(1u << b);
    if ((bits & m) && !(known & m)) {
      char buf[24];
      std::snprintf(buf, sizeof buf, "unknown_0x%04X", m);
      names.emplace_back(buf);
    }
  }
  return names;
}

const char* VehicleStateName(VehicleState s) {
  switch (s) {
    case VehicleState::kNormal:
      return "normal";
    case VehicleState::kEstop:
      return "estop";
    case VehicleState::kException:
      return "exception";
  }
  return "unknown";
}

const char* ControlModeName(ControlMode m) {
  switch (m) {
    case ControlMode::kStandby:
      return "standby";
    case ControlMode::kCan:
      return "can";
    case ControlMode::kUart:
      return "uart";
    case ControlMode::kRc:
      return "rc";
  }
  return "unknown";
}

void ProtocolDetector::Observe(const CanFrame& f) {
  if (f.extended) return;
  // v2 evidence wins: a v2 base never sends 0x151, so once seen it sticks.
  if (f.id == kMotionStateId || f.id == kRcStateId) {
    version_ = ProtocolVersion::kV2;
  } else if (f.id == kV1MotionStateId && version_ == ProtocolVersion::kUnknown) {
    version_ = ProtocolVersion::kV1;
  }
}

Status ProtocolDetector::Check() const {
  switch (version_) {
    case ProtocolVersion::kV2:
      return Status::Ok();
    case ProtocolVersion::kV1:
      return Status(StatusCode::kUnsupportedEncoding,
                    "agilex: base speaks protocol v1 (0x151 seen); only v2 is supported, "
                    "update the chassis firmware");
    case ProtocolVersion::kUnknown:
      break;
  }
  return Status(StatusCode::kNotReady,
                "agilex: protocol version unknown (no 0x221/0x241/0x151 seen yet)");
}

}  // namespace intentnav::can::agilex
