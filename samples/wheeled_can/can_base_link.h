// The wheeled robot of the wheeled_can sample as a sim RobotLink: the host side is the SDK's
// BaseController (waypoint mode: the SDK's planner and path follower) over a real protocol
// driver (AgileX UGV v2 or CiA 402 mecanum drives) on a CAN transport; the robot side is the
// simulated peer on the other end of that transport. The pose given to the SDK is the
// driver's wheel odometry from the peer's feedback frames, anchored at the start pose.
#pragma once

#include <memory>
#include <string>

#include "intentnav/can/base_config.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/frame_transport.h"
#include "intentnav/sim/closed_loop/velocity_loop.h"

namespace intentnav::samples {

struct CanBaseLinkOptions {
  can::BaseConfig base;                // protocol, limits, watchdog, driver options
  std::string transport = "loopback";  // loopback | slcan-pty (the simulated link)
};

class CanBaseLink : public sim::RobotLink {
 public:
  static Status Create(runtime::Navigator* navigator, const CanBaseLinkOptions& options,
                       std::unique_ptr<CanBaseLink>* out);
  ~CanBaseLink() override;

  Status Begin(const sim::AgentState& start, double now) override;
  Status Control(const runtime::UpdateResult& update, bool fresh, const sim::AgentState& believed,
                 double now) override;
  Status Advance(double now, double dt, sim::BodyVelocity* executed) override;
  bool PoseEstimate(sim::AgentState* pose) const override;
  void Blocked() override;

  can::BaseControllerStatus controller_status() const;
  can::BusHealth host_bus() const;
  // Wheel odometry vs the true pose (m), largest so far this episode.
  double odometry_drift() const;

 private:
  struct Impl;
  bool OdometryPose(sim::AgentState* pose) const;
  explicit CanBaseLink(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentnav::samples
