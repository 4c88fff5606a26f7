// A simulated base for either protocol behind one transport, for samples, dry runs and the
// simulator C API's CAN base (intentnav_sim.h, a transport plug-in of intentnav_base): the
// AgileX chassis, or the two CiA 402 drives of a mecanum base (front and rear nodes) on an
// in-process bus bridged to the transport, so both drives answer on one slcan or loopback
// link exactly as they would share a real bus. A test double: never in libintentnav.
#pragma once

#include <memory>

#include "intentnav/can/base_config.h"
#include "intentnav/can/frame_transport.h"
#include "intentnav/can/wheel_kinematics.h"

namespace intentnav::can {

enum class SimCondition : int {
  kRcOverride = 1,  // AgileX only: a remote control takes over
  kEstop = 2,       // AgileX only: the chassis e-stop button
  kFault = 3,       // AgileX motor-driver error bit / CiA 402 fault 0x2310 on the front drive
  kPowerCycle = 5,  // the base reboots (active ignored)
};

class SimulatedCanBase {
 public:
  // The base `config.protocol` describes, answering on `transport` (not owned).
  static Status Create(const BaseConfig& config, FrameTransport* transport,
                       std::unique_ptr<SimulatedCanBase>* out);
  virtual ~SimulatedCanBase() = default;

  // Reads the host's frames, advances the dynamics by dt, sends feedback when due.
  virtual Status Step(double now, double dt) = 0;
  // The body twist the wheels actually drive (base frame).
  virtual BodyTwist velocity() const = 0;
  // The world held the base against an obstacle: the wheels stall for the next step
  // (AgileX; mecanum wheels are modelled as slipping, so their odometry drifts instead).
  virtual void SetStalled() {}
  // kInvalidArgument for a condition the protocol's base does not have.
  virtual Status Set(SimCondition condition, bool active) = 0;
};

}  // namespace intentnav::can
