// A simulated AgileX v2 chassis: the peer on the other end of a FrameTransport, so the base
// adapter, tests and samples exercise the real wire protocol (enable handshake, 0x111 watchdog,
// RC override, e-stop, 20 ms feedback) without hardware. Time is the caller's sim clock.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/agilex_protocol.h"
#include "intentnav/can/frame_transport.h"
#include "intentnav/can/wheel_kinematics.h"
#include "intentnav/core/status.h"

namespace intentnav::can {

struct SimulatedAgilexOptions {
  double max_linear = 1.5;         // m/s
  double max_angular = 2.0;        // rad/s
  double max_lateral = 1.0;        // m/s (0 for a non-omni base)
  double max_linear_accel = 2.0;   // m/s^2
  double max_angular_accel = 4.0;  // rad/s^2
  double max_lateral_accel = 2.0;  // m/s^2
  double watchdog_timeout = 0.5;   // s without 0x111 -> communication protection
  double feedback_period = 0.02;   // s between 0x211/0x221/0x311 bursts
  double track_width = 0.5;        // m, converts the body twist to 0x311 wheel distances
  double battery_voltage = 26.4;   // V
};

class SimulatedAgilexBase {
 public:
  // transport is not owned and must outlive the base; null makes Step() return kNullArgument.
  explicit SimulatedAgilexBase(FrameTransport* transport,
                               const SimulatedAgilexOptions& options = {});

  // Reads pending frames, advances the dynamics by dt and sends feedback when due.
  // Every frame is processed even when one is malformed; the first error is returned
  // (kSizeMismatch / kInvalidArgument naming the frame) and malformed frames change nothing.
  Status Step(double now, double dt);

  // Back to power-up: standby (0x421 needed again), stopped, wheel odometry zeroed.
  void PowerCycle();
  void SetRcOverride(bool active) { rc_override_ = active; }
  void SetEstop(bool active) { estop_ = active; }
  // Latches an exception (vehicle state 2) with these 0x211 error bits until a 0x441 fault
  // clear arrives; the chassis stops while it is latched.
  void InjectFault(uint16_t error_bits) { fault_bits_ = error_bits; }
  void SetPose(const Pose2& pose) { odom_.Reset(pose); }
  // The world held the chassis against an obstacle during the last step: on the next step the
  // wheels stall (no translation, so wheel odometry stops too); turning in place continues.
  void SetStalled() { stall_next_ = true; }

  // True state, for checking what the feedback claims.
  const Pose2& pose() const { return odom_.pose(); }
  const BodyTwist& velocity() const { return velocity_; }
  const agilex::MotionState& commanded() const { return commanded_; }
  agilex::ControlMode control_mode() const;
  bool can_enabled() const { return can_enabled_; }
  bool communication_lost() const { return comm_lost_; }
  const agilex::Odometry& wheel_odometry() const { return wheel_odom_; }
  agilex::SystemStatus system_status() const;
  uint64_t ignored_commands() const { return ignored_commands_; }
  uint64_t rejected_frames() const { return rejected_frames_; }
  const std::string& last_error() const { return last_error_; }

 private:
  Status HandleFrame(const CanFrame& frame, double now);
  static double Slew(double current, double target, double max_rate, double dt);

  FrameTransport* transport_;
  SimulatedAgilexOptions opt_;
  std::vector<CanFrame> rx_;
  bool can_enabled_ = false;
  bool rc_override_ = false;
  bool estop_ = false;
  bool comm_lost_ = false;
  uint16_t fault_bits_ = 0;
  bool stall_next_ = false;
  double last_command_time_ = 0.0;
  double last_now_ = -1.0;
  double next_feedback_ = -1.0;  // < 0: send on the next step
  uint8_t counter_ = 0;
  agilex::MotionState commanded_;
  BodyTwist velocity_;
  WheelOdometry odom_;
  agilex::Odometry wheel_odom_;
  uint64_t ignored_commands_ = 0;
  uint64_t rejected_frames_ = 0;
  std::string last_error_;
};

}  // namespace intentnav::can
