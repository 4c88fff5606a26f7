// Host side of an AgileX UGV v2 base: the enable handshake (0x421 until the 0x211 status
// says CAN mode, and again whenever the base falls back to standby, i.e. after a power
// cycle), 0x111 motion commands, decoding of status / motion / odometry feedback, and the
// mapping of vehicle state, control mode and error bits onto DriverState.
#pragma once

#include <string>
#include <vector>

#include "intentnav/can/agilex_protocol.h"
#include "intentnav/can/base_driver.h"
#include "intentnav/can/frame_transport.h"

namespace intentnav::can {

struct AgilexDriverOptions {
  double enable_retry_period = 0.1;  // s between 0x421 re-sends until CAN mode is reported
  // Omni bases (Scout Mini omni) take a lateral velocity; others reject vy != 0.
  bool omni = false;
  // The protocol leaves the sign of 0x111 bytes 4-5 undocumented: +1 sends body +y (left)
  // as positive, -1 as negative.
  int lateral_sign = 1;
  // Odometry pose from the 0x311 wheel distances (differential) with this track width; with
  // 0 the 0x221 body twist is integrated instead (omni bases, whose wheels do not tell vy).
  double odometry_track_width = 0.0;
  // Fastest a wheel can travel (m/s): a 0x311 step beyond it since the previous frame means
  // the counters restarted or jumped, and odometry is re-referenced instead of jumping.
  // BaseConfig derives it from the controller's speed limits.
  double odometry_max_wheel_speed = 3.0;
  // Error bits that count as a fault even while vehicle state says normal (0: only vehicle
  // state 2 "exception" is a fault). Battery warning and communication protection are not.
  // Fault, e-stop and RC override stay reported (and the controller stopped) after the base
  // clears them, until ClearFault(): the robot never resumes by itself. false only for a
  // base whose vendor documents that resuming is safe.
  bool latch_faults = true;
  uint16_t fault_mask = agilex::kErrBatteryFault | agilex::kErrMotorDriver |
                        agilex::kErrMotor1Comm | agilex::kErrMotor2Comm | agilex::kErrMotor3Comm |
                        agilex::kErrMotor4Comm;
};

class AgilexBaseDriver : public BaseDriver {
 public:
  // transport is not owned and must outlive the driver.
  AgilexBaseDriver(FrameTransport* transport, const AgilexDriverOptions& options = {});

  // kInvalidArgument naming the field for bad options.
  static Status ValidateOptions(const AgilexDriverOptions& options);

  const char* name() const override { return "agilex_v2"; }
  Status Enable(double now) override;
  Status SendVelocity(const BodyTwist& twist, double now) override;
  Status SendStop(double now) override;
  Status Poll(double now) override;
  Status ClearFault(double now) override;
  Status Disable(double now) override;
  DriverStatus status() const override { return status_; }
  double command_period() const override { return 0.02; }  // the base wants >= 50 Hz

  const agilex::Feedback& raw_feedback() const { return raw_; }
  agilex::ProtocolVersion protocol_version() const { return detector_.version(); }
  uint64_t enable_requests() const { return enable_requests_; }
  // Times the base fell back to standby while enabled (power cycles) and was re-enabled.
  uint64_t reenables() const { return reenables_; }

 private:
  Status SendControlMode(bool can_mode, double now);
  void ApplyStatus(const agilex::SystemStatus& s, double now);
  void Latch(DriverState state, const std::string& why);
  void ApplyOdometry(const agilex::Odometry& o, double now);
  void RereferenceOdometry(const std::string& why);

  FrameTransport* transport_;
  AgilexDriverOptions opt_;
  DriverStatus status_;
  agilex::Feedback raw_;
  agilex::ProtocolDetector detector_;
  std::vector<CanFrame> rx_;
  bool want_enabled_ = false;
  bool was_ready_ = false;
  bool latched_ = false;  // a fault / e-stop / override waits for ClearFault()
  double last_enable_sent_ = -1.0;
  double last_motion_stamp_ = -1.0;
  bool have_wheel_odometry_ = false;
  agilex::Odometry last_wheel_odometry_;
  double last_wheel_stamp_ = 0.0;
  WheelOdometry odometry_;
  uint64_t enable_requests_ = 0, reenables_ = 0;
};

}  // namespace intentnav::can
