// A Unitree robot (Go2 or G1) as a sim RobotLink, over real DDS. Host side: the SDK's
// WaypointFollower in velocity mode -> MotionStreamer (fixed-rate re-send, 0.3 s
// watchdog) -> Go2SportClient Move (api 1008) or G1LocoClient SetVelocity (api 7105) on a
// loopback participant. Robot side: SimulatedUnitreeRobot on a second participant of the
// same domain, driven with the sim clock; the twist it executes is what the world moves.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "intentnav/dds/domain_options.h"
#include "intentnav/dds/motion_streamer.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/simulated_unitree_robot.h"
#include "intentnav/runtime/waypoint_follower.h"
#include "intentnav/sim/closed_loop/velocity_loop.h"

namespace intentnav::samples {

enum class PoseSource {
  kSlam,           // the pose the loop measures (a LiDAR SLAM on the robot: ~ the truth)
  kRobotOdometry,  // the simulated robot's own dead reckoning (drifts when it bumps)
};

struct UnitreeLinkOptions {
  dds::UnitreeFlavor flavor = dds::UnitreeFlavor::kGo2;
  std::string service = "sport";
  dds::DomainOptions domain;  // both participants join it (same process)
  dds::MotionStreamerOptions streamer;
  runtime::WaypointFollowerOptions follower;
  PoseSource pose = PoseSource::kSlam;
  // Wall-clock bound on waiting for the robot to take the requests sent this tick.
  double delivery_wait_s = 0.005;
  double match_timeout_s = 5.0;  // discovery of the robot's request reader
};

// Per episode (from Begin) unless noted.
struct UnitreeLinkStats {
  uint64_t velocity_requests = 0;  // Move / SetVelocity sent by the streamer
  uint64_t stop_requests = 0;      // StopMove / SetVelocity(0) sent
  uint64_t watchdog_stops = 0;
  uint64_t send_errors = 0;
  uint64_t robot_requests = 0;  // taken by the simulated robot
  uint64_t robot_malformed = 0;
  uint64_t robot_unknown_api = 0;
  uint64_t late_deliveries = 0;  // ticks the robot had not seen the newest request in time
  double max_delivery_wait_ms = 0.0;
  int blocked_ticks = 0;
  int follower_collisions = 0;
  int follower_replans = 0;
};

// Opens Go2SportClient (flavor kGo2) or G1LocoClient (kG1) on `service` and waits until
// a robot's request reader matches (kTimeout as unitree error 3102 otherwise).
Status OpenVelocityClient(const dds::Participant& participant, dds::UnitreeFlavor flavor,
                          const std::string& service, double match_timeout_s,
                          std::unique_ptr<dds::VelocityClient>* out);

class UnitreeLink : public sim::RobotLink {
 public:
  static Status Create(runtime::Navigator* navigator, const UnitreeLinkOptions& options,
                       std::unique_ptr<UnitreeLink>* out);
  ~UnitreeLink() override;

  Status Begin(const sim::AgentState& start, double now) override;
  Status Control(const runtime::UpdateResult& update, bool fresh, const sim::AgentState& believed,
                 double now) override;
  Status Advance(double now, double dt, sim::BodyVelocity* executed) override;
  bool PoseEstimate(sim::AgentState* pose) const override;
  void Blocked() override;

  // Streams a slow twist, then goes silent and measures how long after the last target
  // the watchdog's stop reached the robot (and that the robot stopped). Run between
  // episodes; does not count in the episode stats.
  Status MeasureWatchdog(double* deadline_s, bool* robot_stopped);

  UnitreeLinkStats stats() const;
  dds::SimulatedRobotState robot_state() const;

 private:
  struct Impl;
  explicit UnitreeLink(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentnav::samples
