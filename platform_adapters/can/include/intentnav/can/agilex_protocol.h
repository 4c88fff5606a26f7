// AgileX UGV CAN protocol v2 (Scout 2.0 / Scout Mini / Tracer / Hunter 2 / Ranger): pure
// encode/decode of the frames, no I/O, so the base adapter and the simulated base share it.
// All multi-byte fields are big-endian; units on the API side are SI (m/s, rad/s, rad, m, V, A).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/can_frame.h"
#include "intentnav/core/status.h"

namespace intentnav::can::agilex {

// Identifiers (standard 11-bit).
constexpr uint32_t kMotionCommandId = 0x111;
constexpr uint32_t kLightControlId = 0x121;
constexpr uint32_t kBrakeId = 0x131;
constexpr uint32_t kMotionModeId = 0x141;
constexpr uint32_t kV1MotionStateId = 0x151;  // only seen on v1 firmware
constexpr uint32_t kSystemStatusId = 0x211;
constexpr uint32_t kMotionStateId = 0x221;
constexpr uint32_t kLightStateId = 0x231;
constexpr uint32_t kRcStateId = 0x241;
constexpr uint32_t kActuatorHighSpeedFirstId = 0x251;  // motor 1
constexpr uint32_t kActuatorHighSpeedLastId = 0x258;   // motor 8
constexpr uint32_t kActuatorLowSpeedFirstId = 0x261;
constexpr uint32_t kActuatorLowSpeedLastId = 0x268;
constexpr uint32_t kOdometryId = 0x311;
constexpr uint32_t kControlModeId = 0x421;
constexpr uint32_t kFaultClearId = 0x441;

constexpr int kMaxActuators = 8;

enum class VehicleState : uint8_t { kNormal = 0, kEstop = 1, kException = 2 };
enum class ControlMode : uint8_t { kStandby = 0, kCan = 1, kUart = 2, kRc = 3 };

// Common 0x211 error-bit masks (model-specific beyond these; see the reference).
constexpr uint16_t kErrBatteryFault = 0x0001;
constexpr uint16_t kErrBatteryWarning = 0x0002;
constexpr uint16_t kErrRcLoss = 0x0004;
constexpr uint16_t kErrMotor1Comm = 0x0008;
constexpr uint16_t kErrMotor2Comm = 0x0010;
constexpr uint16_t kErrMotor3Comm = 0x0020;
constexpr uint16_t kErrMotor4Comm = 0x0040;
constexpr uint16_t kErrMotorDriver = 0x0100;
constexpr uint16_t kErrHighLevelComm = 0x0200;  // communication protection (0x111 watchdog)

struct SystemStatus {
  VehicleState vehicle_state = VehicleState::kNormal;
  ControlMode control_mode = ControlMode::kStandby;
  double battery_voltage = 0.0;  // V
  uint16_t error_bits = 0;
  uint8_t counter = 0;  // rolling counter, byte 7
};

// 0x111 command and 0x221 feedback share layout and units.
struct MotionState {
  double linear = 0.0;    // m/s, body x
  double angular = 0.0;   // rad/s, about body z (CCW positive)
  double lateral = 0.0;   // m/s, body y (Scout Mini omni; sign convention undocumented)
  double steering = 0.0;  // rad (Ackermann models)
};

struct Odometry {
  double left = 0.0;   // m, accumulated left wheel distance
  double right = 0.0;  // m
};

struct ActuatorHighSpeed {
  int motor = 0;         // 1..8 (0x251 -> 1)
  int rpm = 0;           // motor speed
  double current = 0.0;  // A
  int32_t pulses = 0;    // encoder count
};

struct Feedback {
  bool has_status = false;
  SystemStatus status;
  bool has_motion = false;
  MotionState motion;
  bool has_odometry = false;
  Odometry odometry;
  std::array<bool, kMaxActuators> has_actuator{};
  std::array<ActuatorHighSpeed, kMaxActuators> actuators{};  // index motor - 1
};

enum class DecodeResult : int { kApplied = 0, kIgnored = 1 };

// --- Encoders. Values beyond the int16 field saturate (a too-fast command still means
// "full speed" in that direction); NaN/Inf -> kInvalidArgument naming the field, frame untouched.
Status EncodeMotion(double linear, double angular, double lateral, double steering,
                    CanFrame* frame);
Status EncodeMotion(const MotionState& motion, CanFrame* frame);
CanFrame EncodeControlMode(bool can_mode);  // 0x421, byte 0 = 1 CAN mode, 0 standby
CanFrame EncodeFaultClear();                // 0x441
CanFrame EncodeBrake(bool lock);            // 0x131, byte 0 = 1 lock, 0 unlock

// Encoders for the base side (simulated base, tests).
CanFrame EncodeSystemStatus(const SystemStatus& status);
Status EncodeMotionState(const MotionState& motion, CanFrame* frame);  // 0x221
CanFrame EncodeOdometry(const Odometry& odometry);                     // 0x311, saturating
Status EncodeActuatorHighSpeed(const ActuatorHighSpeed& actuator, CanFrame* frame);

// --- Decoders: kInvalidArgument for a wrong ID / remote / extended frame, kSizeMismatch for
// a wrong DLC, kInvalidArgument for out-of-range enum bytes; the message names the frame.
Status DecodeMotionCommand(const CanFrame& frame, MotionState* out);            // 0x111
Status DecodeControlMode(const CanFrame& frame, bool* can_mode);                // 0x421
Status DecodeSystemStatus(const CanFrame& frame, SystemStatus* out);            // 0x211
Status DecodeMotionState(const CanFrame& frame, MotionState* out);              // 0x221
Status DecodeOdometry(const CanFrame& frame, Odometry* out);                    // 0x311
Status DecodeActuatorHighSpeed(const CanFrame& frame, ActuatorHighSpeed* out);  // 0x251-8

// Updates the matching part of *feedback. Unknown IDs are not errors: *result = kIgnored.
Status Decode(const CanFrame& frame, Feedback* feedback, DecodeResult* result = nullptr);

// True when an RC transmitter has taken over (CAN commands are overridden).
bool RcOverride(const SystemStatus& status);
// Names of the set error bits ("battery_fault", ..., "unknown_0x0400") for logs.
std::vector<std::string> ErrorBitNames(uint16_t error_bits);
const char* VehicleStateName(VehicleState state);
const char* ControlModeName(ControlMode mode);

// Protocol version detection from frame IDs seen on the bus.
enum class ProtocolVersion : int { kUnknown = 0, kV1 = 1, kV2 = 2 };
class ProtocolDetector {
 public:
  void Observe(const CanFrame& frame);
  ProtocolVersion version() const { return version_; }
  // kOk for v2; kNotReady while unknown; kUnsupportedEncoding for v1.
  Status Check() const;

 private:
  ProtocolVersion version_ = ProtocolVersion::kUnknown;
};

}  // namespace intentnav::can::agilex
