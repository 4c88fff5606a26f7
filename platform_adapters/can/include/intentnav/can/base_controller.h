// Turns navigation output into base commands, safely: velocity commands (from a teleop, an
// external planner, or the SDK's WaypointFollower) or the Navigator's waypoints (planned and
// followed here with the SDK's planner and path follower) become BaseDriver commands at a
// fixed rate, after velocity and acceleration limits. A watchdog commands zero velocity
// when the command source, the pose or the base's feedback goes stale (default 300 ms,
// below the bases' own 500 ms), and an e-stop latches zero until released and a new
// command arrives. Faults the base reports latch in the drivers until ClearFault(). State changes
// and faults go to the process log and are readable as BaseControllerStatus (and through
// the C API's intentnav_base_* calls).
#pragma once

#include <memory>
#include <string>

#include "intentnav/can/base_driver.h"
#include "intentnav/core/status.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/runtime/waypoint_follower.h"

namespace intentnav::can {

struct VelocityLimits {
  double max_vx = 0.5;  // m/s, |forward|
  double max_vy = 0.0;  // m/s, |lateral|; 0 for non-holonomic bases
  double max_wz = 1.0;  // rad/s
  double max_ax = 1.0;  // m/s^2
  double max_ay = 1.0;  // m/s^2
  double max_aw = 2.0;  // rad/s^2
};

struct BaseControllerOptions {
  VelocityLimits limits;
  double command_rate = 50.0;  // Hz; raised to the driver's minimum if lower
  // Watchdog deadlines (s): the latest velocity command or Navigator update, the latest pose
  // (waypoint mode only), the latest feedback frame from the base.
  double command_timeout = 0.3;
  double pose_timeout = 0.3;
  double feedback_timeout = 0.3;
  runtime::WaypointFollowerOptions follower;  // waypoint mode
};

enum class SafetyStop : int {
  kNone = 0,
  kEstop = 1,           // Estop(true) from the host
  kCommandStale = 2,    // no velocity command / navigator update within command_timeout
  kPoseStale = 3,       // waypoint mode: no pose within pose_timeout
  kFeedbackStale = 4,   // nothing heard from the base within feedback_timeout
  kDriverNotReady = 5,  // the base is enabling, faulted, overridden or in its own e-stop
  kIdle = 6,            // no command source yet
};
const char* SafetyStopName(SafetyStop stop);

struct BaseControllerStatus {
  DriverStatus driver;
  SafetyStop stop = SafetyStop::kIdle;
  BodyTwist requested;  // before limits
  BodyTwist commanded;  // last twist sent to the driver
  uint64_t commands_sent = 0;
  uint64_t watchdog_trips = 0;   // transitions into a stale-data stop
  double last_trip_time = -1.0;  // caller clock of the latest trip
  uint64_t send_errors = 0;
  std::string last_error;
};

class BaseController {
 public:
  // driver is not owned and must outlive the controller; navigator (waypoint mode only) too.
  static Status Create(BaseDriver* driver, const BaseControllerOptions& options,
                       std::unique_ptr<BaseController>* out);
  static Status ValidateOptions(const BaseControllerOptions& options);

  // Velocity mode: the latest body twist (base frame). Starts the command watchdog.
  Status SetVelocity(const BodyTwist& twist, double now);
  // Waypoint mode: follow the navigator's waypoints with the SDK planner / path follower.
  // Feed every Navigator::Update() result and every pose (odometry or SLAM, world frame).
  Status FollowNavigator(runtime::Navigator* navigator);
  Status SetUpdate(const runtime::UpdateResult& update, double now);
  Status SetPose(const Eigen::Vector2d& position, double yaw, double stamp);

  // Latching host e-stop: zero velocity now and on every tick until released, and after the
  // release until the next SetVelocity() / SetUpdate().
  Status Estop(bool engaged, double now);

  // Reads the base, runs the watchdog, and sends a command when one is due. Commands follow
  // a fixed timeline (slot n at first + n / command_rate), so any tick rate at or above the
  // command rate gives exactly the command rate on average; a stop goes out at once.
  // Call at the command rate or faster (twice it keeps the jitter under half a period);
  // never blocks.
  Status Tick(double now);

  BaseControllerStatus status() const { return status_; }
  BaseDriver* driver() const { return driver_; }
  const runtime::WaypointFollower* follower() const { return follower_.get(); }

 private:
  BaseController(BaseDriver* driver, const BaseControllerOptions& options);
  BodyTwist Limit(const BodyTwist& requested, double dt) const;
  void SetStop(SafetyStop stop, double now);
  void AdvanceTimeline(double now);
  Status CheckTime(double now, const char* what) const;

  BaseDriver* driver_;
  BaseControllerOptions opt_;
  BaseControllerStatus status_;
  double period_ = 0.02;
  double last_tick_ = -1.0, last_send_ = -1.0;
  double next_send_ = -1.0;  // the command timeline's next slot
  // After an e-stop (the host's or the base's) only a command given after it was released
  // moves the base again.
  bool awaiting_new_command_ = false;
  double last_command_ = -1.0, last_pose_ = -1.0;
  bool estop_ = false;
  DriverState last_driver_state_ = DriverState::kDisconnected;
  // Waypoint mode.
  runtime::Navigator* navigator_ = nullptr;
  std::unique_ptr<runtime::WaypointFollower> follower_;
  runtime::UpdateResult update_;
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  double yaw_ = 0.0;
  bool decision_requested_ = false;  // for the waypoint the follower gave up (once per give-up)
};

}  // namespace intentnav::can
