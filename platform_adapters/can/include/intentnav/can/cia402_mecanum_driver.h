// BaseDriver for a 4-wheel mecanum base on two dual-channel CANopen CiA 402 velocity drives
// (ZLAC8015D-style): front drive = FL/FR, rear drive = RL/RR, one FrameTransport. Enable
// runs NMT pre-op -> SDO configuration -> NMT start -> controlword 0x06/0x07/0x0F on both
// nodes, checking the statusword after every controlword; Poll watches heartbeats, EMCY,
// the statusword and TPDO1 wheel speeds (-> measured twist and odometry).
// Power cycle: a boot-up (or a pre-operational heartbeat from a node that was operational)
// while kReady stops both drives and, by default, re-runs the enable chain on the rebooted
// node (kEnabling, then kReady again without the caller's help, like AgilexBaseDriver);
// with auto_reenable = false the driver reports kDisconnected and waits for Enable().
// A reboot noticed only after the heartbeat timed out stays a latched kFault (the drive was
// gone for longer than the consumer allows): ClearFault() brings it back.
// Faults: EMCY (code from the frame, then 0x603F read), a Fault statusword from the
// periodic 0x6041 read, a lost heartbeat, a drive whose TPDO1 wheel feedback went silent
// (per drive: its heartbeat may go on), a node NMT-stopped by someone else, bus-off.
// The measured twist and odometry use one new TPDO from each drive per step, never a
// silent drive's last values.
// Every fault also sends zero velocity to both drives, so one wheel pair never keeps going.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/base_driver.h"
#include "intentnav/can/canopen_protocol.h"
#include "intentnav/can/frame_transport.h"
#include "intentnav/can/sdo_client.h"
#include "intentnav/can/wheel_kinematics.h"

namespace intentnav::can {

enum class Cia402VelocityPath : int {
  kRpdo = 0,  // RPDO1 (0x200 + node), both channels in one frame: the normal path
  kSdo = 1,   // SDO writes of 0x60FF sub 1/2: slower, acknowledged, no PDO mapping needed
};

struct Cia402MecanumOptions {
  uint8_t front_node = 1;
  uint8_t rear_node = 2;
  // Channel (0x60FF/0x606C sub-index, 1 or 2) of each wheel on its drive.
  uint8_t front_left_channel = 1;
  uint8_t front_right_channel = 2;
  uint8_t rear_left_channel = 1;
  uint8_t rear_right_channel = 2;
  MecanumParams kinematics;        // geometry and per-wheel signs (mirror-mounted motors)
  double gear_ratio = 1.0;         // motor revolutions per wheel revolution (hub motors: 1)
  int32_t max_rpm = 1000;          // motor rpm a command may ask for (ZLAC: +-1000)
  uint32_t acceleration_ms = 200;  // 0x6083
  uint32_t deceleration_ms = 200;  // 0x6084
  // Sub-indices 0x6083/0x6084 are written at: ZLAC has one per channel; {0} for a drive
  // with a single object. Vendors disagree, hence configurable.
  std::vector<uint8_t> ramp_subindices{1, 2};
  uint16_t heartbeat_period_ms = 100;  // 0x1017 on each drive
  double heartbeat_timeout = 0.0;      // s without a heartbeat -> kFault; 0 = 3 x period
  // ZLAC 0x2000 communication-loss protection (ms). 0 = not written (drive keeps its own
  // setting, off by default); vendor-specific, so opt-in.
  uint16_t comm_loss_ms = 0;
  Cia402VelocityPath velocity_path = Cia402VelocityPath::kRpdo;
  // Writes the RPDO1/TPDO1 mapping (0x1400/0x1600/0x1800/0x1A00) during Enable so the PDOs
  // carry exactly 0x60FF/0x606C sub 1 and 2; off for drives whose defaults already do.
  bool configure_pdo_mapping = true;
  uint16_t tpdo_period_ms = 20;  // 0x1800:05 event timer, with the mapping
  // s a drive's TPDO1 may stay silent while kReady (its heartbeat may still be alive)
  // before both drives are stopped with kFault; 0 = 5 x tpdo_period_ms.
  double feedback_timeout = 0.0;
  double feedback_rpm_per_unit = 0.1;  // 0x606C units (ZLAC: 0.1 rpm)
  SdoClientOptions sdo;                // timeout 0.1 s, 2 retries
  double state_timeout = 0.5;          // s for the statusword to follow a controlword
  double status_poll_period = 0.1;     // s between 0x6041 reads while ready (fault watch)
  bool auto_reenable = true;           // see the power-cycle note above
};

class Cia402MecanumDriver : public BaseDriver {
 public:
  // transport is not owned and must outlive the driver.
  Cia402MecanumDriver(FrameTransport* transport, const Cia402MecanumOptions& options = {});

  const char* name() const override { return "cia402_mecanum"; }
  // kInvalidArgument for bad options, kNotReady when the transport is closed / bus-off.
  Status Enable(double now) override;
  // kNotReady unless kReady; kInvalidArgument when a wheel would exceed max_rpm (nothing
  // is sent) or the twist is not finite.
  Status SendVelocity(const BodyTwist& twist, double now) override;
  Status SendStop(double now) override;
  Status Poll(double now) override;
  // Controlword 0x80 (fault reset) on both drives, then the whole enable chain again.
  Status ClearFault(double now) override;
  // Zero velocity, controlword 0x06 (shutdown: power stage off, drive stays configured),
  // then NMT pre-operational (stray PDOs ignored, SDO still answers). -> kDisconnected.
  Status Disable(double now) override;

  DriverStatus status() const override;
  double command_period() const override { return 0.02; }

  // Checks the options (node ids, channels, kinematics, scales); Enable() calls it.
  Status ValidateOptions() const;
  const Cia402MecanumOptions& options() const { return opt_; }
  // Newest error that did not change state or came with a state change to kDisconnected.
  const std::string& last_error() const { return last_error_; }
  // Motor rpm of the last command, FL, FR, RL, RR (after signs and gear ratio).
  const std::array<int32_t, 4>& last_command_rpm() const { return last_rpm_; }
  // Wheel speeds from the newest TPDOs, FL, FR, RL, RR, rad/s (motor sign applied as
  // MecanumKinematics expects).
  const std::array<double, 4>& wheel_feedback() const { return wheel_speed_; }
  uint64_t power_cycles_detected() const { return power_cycles_; }
  uint64_t enables_completed() const { return enables_completed_; }

 private:
  enum Tag : uint32_t { kTagEnable = 1, kTagVelocity, kTagStatusPoll, kTagFaultCode, kTagDisable };
  struct Step {
    enum Kind { kNmt, kWrite, kExpect } kind = kNmt;
    canopen::NmtCommand nmt = canopen::NmtCommand::kStart;
    uint16_t index = 0;
    uint8_t subindex = 0;
    uint32_t value = 0;
    uint8_t size = 0;
    // kExpect: the state to reach; kUnknown = anything but a fault.
    canopen::Cia402State expect = canopen::Cia402State::kUnknown;
    bool tolerate_fault = false;  // kExpect after a fault reset: Fault may linger a while
  };
  struct Node {
    Node(FrameTransport* t, uint8_t node_id, const SdoClientOptions& o)
        : id(node_id), sdo(t, node_id, o) {}
    uint8_t id;
    SdoClient sdo;
    std::vector<Step> steps;
    std::size_t step = 0;
    bool active = false;   // sequence running
    bool waiting = false;  // an SDO of the current step is outstanding
    uint64_t txn = 0;
    double step_start = 0.0;
    uint16_t last_controlword = 0;
    bool done = false;  // reached OperationEnabled in this enable
    bool heartbeat_armed = false;
    double last_heartbeat = 0.0;
    bool start_sent = false;
    bool seen_operational = false;
    int writes_acked = 0;  // in this sequence: a reboot after one means starting over
    double next_status_poll = 0.0;
    bool has_feedback = false;
    bool new_sample = false;      // a TPDO not yet used for a twist
    double feedback_since = 0.0;  // newest TPDO (or the end of the enable)
    canopen::ChannelPair raw;
  };

  void StartSequence(Node* node, bool fault_reset, double now);
  void StartAll(bool fault_reset, double now);
  Status Advance(Node* node, double now);
  void HandleResult(Node* node, const SdoResult& result, double now, Status* first_error);
  Status AdvanceAll(double now);
  void FailEnable(Node* node, const Status& why, double now, Status* first_error);
  void EnterFault(Node* node, const std::string& why, uint32_t code, bool read_code, double now);
  void OnReboot(Node* node, const char* how, double now, Status* first_error);
  Status HandleFrame(const CanFrame& frame, double now, Status* first_error);
  void ApplyFeedback(double now);
  Node* FindNode(uint8_t id);
  double heartbeat_timeout() const;
  double feedback_timeout() const;
  void ForgetFeedback();

  FrameTransport* transport_;
  Cia402MecanumOptions opt_;
  MecanumKinematics kinematics_;
  std::array<Node, 2> nodes_;  // front, rear
  std::vector<CanFrame> rx_;
  DriverStatus status_;
  bool want_enabled_ = false;
  std::string last_error_;
  std::array<int32_t, 4> last_rpm_{};
  std::array<double, 4> wheel_speed_{};
  WheelOdometry odometry_;
  double last_feedback_stamp_ = -1.0;
  uint64_t power_cycles_ = 0;
  uint64_t enables_completed_ = 0;
};

}  // namespace intentnav::can
