// The host side of one wheeled base's CAN protocol, as the BaseController sees it: bring the
// base up, send one body-velocity command, read feedback. Implementations: AgilexBaseDriver
// (AgileX UGV v2) and Cia402MecanumDriver (two CANopen CiA 402 dual-channel drives). Every
// call is non-blocking and takes the caller's clock, so the same code runs against a real
// bus, slcan or a simulated peer in lock-step tests.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/can/wheel_kinematics.h"
#include "intentnav/core/status.h"

namespace intentnav::can {

enum class DriverState : int {
  kDisconnected = 0,  // nothing heard from the base yet (or after Disable)
  kEnabling = 1,      // enable sequence in progress (control mode / NMT / controlword)
  kReady = 2,         // accepts motion commands
  kFault = 3,         // the base reports a fault; ClearFault() may bring it back
  kOverridden = 4,    // a remote control or the base's own mode has taken over
  kEstop = 5,         // the base's emergency stop is engaged
};

const char* DriverStateName(DriverState state);

struct DriverFeedback {
  bool valid = false;     // at least one feedback frame decoded since Enable()
  double stamp = -1.0;    // s, caller clock of the newest feedback frame
  BodyTwist measured;     // body twist reported by the base (or from wheel speeds)
  Pose2 odometry;         // dead-reckoned pose in the base's odometry frame
  uint64_t frames = 0;    // feedback frames decoded
  uint64_t rejected = 0;  // frames with a known id that failed to decode
  // Times odometry was re-referenced: the base's counters restarted (power cycle) or
  // stepped farther than the wheels can travel; the pose carries on without the jump.
  uint64_t odometry_rereferences = 0;
};

struct DriverStatus {
  DriverState state = DriverState::kDisconnected;
  std::string fault;        // human-readable reason for kFault / kOverridden / kEstop; else empty
  uint32_t fault_code = 0;  // protocol's own code (AgileX error bits, CiA 402 0x603F), 0 none
  DriverFeedback feedback;
};

class BaseDriver {
 public:
  virtual ~BaseDriver() = default;
  virtual const char* name() const = 0;

  // Starts (or restarts, e.g. after the base was power-cycled) the enable sequence; progress
  // happens in Poll(). kNotReady when the transport is down.
  virtual Status Enable(double now) = 0;
  // Sends one motion command. The driver clamps nothing: limits are the controller's job;
  // kInvalidArgument for a twist the protocol cannot encode, kNotReady unless kReady.
  virtual Status SendVelocity(const BodyTwist& twist, double now) = 0;
  // Sends a zero-velocity command even when not kReady (best effort, for watchdog/e-stop).
  virtual Status SendStop(double now) = 0;
  // Reads every pending frame and advances the enable sequence / fault detection.
  // Returns the first decode error (the state is still updated from the good frames).
  virtual Status Poll(double now) = 0;
  // Asks the base to clear a latched fault (AgileX 0x441, CiA 402 controlword 0x80).
  virtual Status ClearFault(double now) = 0;
  // Takes the base out of command mode (standby / disable voltage).
  virtual Status Disable(double now) = 0;

  virtual DriverStatus status() const = 0;
  // Smallest command period the protocol needs (AgileX: 0.02 s for its 50 Hz minimum).
  virtual double command_period() const = 0;
};

}  // namespace intentnav::can
