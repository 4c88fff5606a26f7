// SimulatedUnitreeRobot: the robot side of the Unitree request/response protocol, for
// tests and samples. It reads rt/api/<service>/request, parses the JSON of the motion
// calls (Go2: Move/StopMove/BalanceStand/...; G1: SetVelocity/SetFsmId), integrates the
// body twist in its own frame, replies when a request asks for it (code 0, 3203 for an
// unknown api id, 3204 for malformed JSON) and can publish nav_msgs/Odometry so the ROS
// path closes too.
//
// Poll(now) drives it with the caller's clock; Start() runs Poll on a thread with the
// steady clock instead. All accessors are thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/dds/entity.h"
#include "intentnav/dds/odometry.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_publisher.h"

namespace intentnav::dds {

enum class UnitreeFlavor { kGo2, kG1 };

struct SimulatedUnitreeRobotOptions {
  UnitreeFlavor flavor = UnitreeFlavor::kGo2;
  std::string service = "sport";
  // Go2: a Move keeps effect this long, then the robot stops unless a new Move came
  // (<= 0: until StopMove). G1 holds each SetVelocity for its own "duration".
  double go2_move_hold_s = 0.5;
  double x0 = 0.0, y0 = 0.0, yaw0 = 0.0;  // initial pose in the odometry frame
  bool publish_odometry = false;
  std::string odometry_topic = "/state_estimation";
  std::string odometry_frame_id = "map";
  std::string odometry_child_frame_id = "sensor";
  double odometry_period_s = 0.02;
  // requests() keeps the newest this many (memory stays bounded in long samples).
  std::size_t request_log_capacity = 4096;
};

struct SimulatedRequest {
  int64_t id = 0;
  int64_t api_id = 0;
  std::string parameter;
  bool noreply = false;
  double received_time = 0.0;  // the `now` of the Poll that took it
  int32_t reply_code = 0;      // what the robot answered (or would have)
};

struct SimulatedRobotState {
  double x = 0.0, y = 0.0, yaw = 0.0;               // pose in the odometry frame
  double cmd_vx = 0.0, cmd_vy = 0.0, cmd_wz = 0.0;  // last commanded body twist
  double vx = 0.0, vy = 0.0, wz = 0.0;              // body twist now (zero after hold expiry)
  double command_expires = 0.0;                     // caller time the command stops holding
  std::string mode = "stand";                       // last mode call ("balance_stand", "damp", ...)
  int fsm_id = 0;
  uint64_t requests = 0;
  uint64_t move_requests = 0;  // Go2 Move or G1 SetVelocity with non-zero velocity
  uint64_t stop_requests = 0;  // Go2 StopMove or G1 SetVelocity(0,0,0)
  uint64_t malformed_requests = 0;
  uint64_t unknown_api_requests = 0;
  uint64_t replies_sent = 0;
  double last_stop_time = -1.0;  // received_time of the last stop request, -1 before any
  double time = 0.0;             // the last Poll time
};

class SimulatedUnitreeRobot {
 public:
  SimulatedUnitreeRobot() = default;
  ~SimulatedUnitreeRobot();
  SimulatedUnitreeRobot(const SimulatedUnitreeRobot&) = delete;
  SimulatedUnitreeRobot& operator=(const SimulatedUnitreeRobot&) = delete;

  Status Open(const Participant& participant, const SimulatedUnitreeRobotOptions& options = {});

  // Integrates the body to `now`, then takes and executes pending requests (stamped `now`),
  // replies, publishes odometry when due. kTimeBackwards if now < last Poll time.
  Status Poll(double now);
  // Background Poll every period_s on the steady clock, in seconds since `epoch` (pass
  // the caller's own epoch to share its clock; default: the moment of the call).
  Status Start(double period_s = 0.002);
  Status Start(double period_s, std::chrono::steady_clock::time_point epoch);
  void Stop();

  SimulatedRobotState state() const;
  std::vector<SimulatedRequest> requests() const;
  // Number of readers matched with the response writer (clients that listen).
  uint32_t response_matched_readers() const;

 private:
  void IntegrateTo(double now);
  int32_t Execute(SimulatedRequest* request);
  int32_t ExecuteGo2(const SimulatedRequest& request);
  int32_t ExecuteG1(const SimulatedRequest& request);
  void Command(double vx, double vy, double wz, double hold_s);
  Status Reply(const SimulatedRequest& request, int32_t code, const std::string& data);

  SimulatedUnitreeRobotOptions options_;
  Entity request_topic_, response_topic_, request_reader_, response_writer_;
  Ros2OdometryPublisher odometry_;
  mutable std::mutex mu_;  // guards state_, log_ and the Poll body
  SimulatedRobotState state_;
  std::vector<SimulatedRequest> log_;
  bool started_time_ = false;
  double last_odometry_ = -1e300;
  std::thread thread_;
  std::atomic<bool> running_{false};
};

}  // namespace intentnav::dds
