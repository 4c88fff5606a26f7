// A simulated dual-channel CiA 402 velocity drive (ZLAC8015D-like): ONE CANopen node on the
// far side of a FrameTransport, with an object dictionary behind an expedited SDO server,
// the NMT and CiA 402 state machines, ramped wheel speeds, TPDO1 feedback, heartbeats and
// the vendor's communication-loss watchdog. A mecanum base is two of these (front and rear)
// on one bus. Time is the caller's sim clock, as in SimulatedAgilexBase.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "intentnav/can/canopen_protocol.h"
#include "intentnav/can/frame_transport.h"
#include "intentnav/core/status.h"

namespace intentnav::can {

struct SimulatedCia402Options {
  uint8_t node_id = 1;
  int32_t max_rpm = 1000;                  // 0x60FF range; larger writes abort with value range
  double rated_rpm = 1000.0;               // 0x6083/0x6084 are the ms to ramp 0 <-> rated_rpm
  double velocity_units_per_rpm = 10.0;    // 0x606C / TPDO1 units (ZLAC: 0.1 rpm)
  double tpdo_period = 0.02;               // s, when 0x1800:05 (event timer) is 0
  uint16_t default_heartbeat_ms = 0;       // 0x1017 after power-on (ZLAC ships with it off)
  uint32_t device_type = 0x00020192;       // 0x1000: CiA 402 servo drive profile
  uint16_t comm_loss_fault_code = 0x8130;  // 0x603F on a 0x2000 watchdog trip
  double fault_reset_delay = 0.0;          // s the statusword stays Fault after a reset
};

class SimulatedCia402Drive {
 public:
  // transport is not owned and must outlive the drive; null makes Step() return
  // kNullArgument. The drive powers on at the first Step() (boot-up message).
  explicit SimulatedCia402Drive(FrameTransport* transport,
                                const SimulatedCia402Options& options = {});

  // Reads pending frames (replying to SDOs at once), advances the ramps by dt, checks the
  // watchdog and sends heartbeat/TPDO when due. Every frame is processed even when one is
  // malformed; the first error is returned and malformed frames change nothing.
  Status Step(double now, double dt);

  // Latches a drive fault: statusword Fault, 0x603F = code, EMCY sent, motors stop.
  void InjectFault(uint16_t code);
  // Off: silent (no heartbeat, no replies), wheels coast to a stop. On: power-on reset of
  // the object dictionary and a boot-up message. PowerCycle() = off then on.
  void SetPowered(bool on);
  void PowerCycle();

  // Truth, for checking what the host claims.
  canopen::NmtState nmt_state() const { return nmt_; }
  canopen::Cia402State cia402_state() const { return state_; }
  uint16_t statusword() const;
  uint16_t error_code() const { return error_code_; }
  bool powered() const { return powered_; }
  int8_t mode() const { return mode_; }
  // Channel 0 = sub-index 1, channel 1 = sub-index 2.
  // `channel` below is the 0-based index: 0 is sub-index 1, 1 is sub-index 2.
  int32_t target_rpm(int channel) const { return target_rpm_[channel & 1]; }
  double actual_rpm(int channel) const { return actual_rpm_[channel & 1]; }
  double wheel_velocity(int channel) const;                              // rad/s
  double wheel_angle(int channel) const { return angle_[channel & 1]; }  // rad, unwrapped
  uint16_t heartbeat_ms() const { return heartbeat_ms_; }
  uint16_t comm_loss_ms() const { return comm_loss_ms_; }
  uint32_t accel_ms(int channel) const { return accel_ms_[channel & 1]; }
  uint32_t decel_ms(int channel) const { return decel_ms_[channel & 1]; }
  // Generic communication objects (PDO parameters) written by the host, for inspection.
  uint32_t object(uint16_t index, uint8_t subindex) const;
  uint64_t sdo_requests() const { return sdo_requests_; }
  uint64_t sdo_aborts() const { return sdo_aborts_; }
  uint64_t rpdo_accepted() const { return rpdo_accepted_; }
  uint64_t rpdo_ignored() const { return rpdo_ignored_; }  // not operational / not enabled
  uint64_t rejected_frames() const { return rejected_frames_; }
  uint64_t boot_count() const { return boot_count_; }
  const std::string& last_error() const { return last_error_; }
  const SimulatedCia402Options& options() const { return opt_; }

 private:
  Status HandleFrame(const CanFrame& frame, double now);
  Status HandleSdo(const canopen::SdoMessage& request, double now);
  // Returns the abort code (0 = ok).
  uint32_t ReadObject(uint16_t index, uint8_t sub, uint32_t* value, uint8_t* size) const;
  uint32_t WriteObject(uint16_t index, uint8_t sub, uint32_t value, uint8_t size, double now);
  void ApplyControlword(uint16_t cw, double now);
  void LeaveFault();
  void EnterFault(uint16_t code);
  void PowerOn();
  void ResetApplication();
  void ResetCommunication();
  Status Send(const CanFrame& frame);
  bool Operational() const;

  FrameTransport* transport_;
  SimulatedCia402Options opt_;
  std::vector<CanFrame> rx_;
  bool powered_ = true;
  bool boot_pending_ = true;  // boot-up message goes out at the next Step
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  canopen::Cia402State state_ = canopen::Cia402State::kSwitchOnDisabled;
  uint16_t controlword_ = 0;
  uint16_t error_code_ = 0;
  int8_t mode_ = 0;
  std::array<uint32_t, 2> accel_ms_{}, decel_ms_{};
  std::array<int32_t, 2> target_rpm_{};
  std::array<double, 2> actual_rpm_{};
  std::array<double, 2> angle_{};
  uint16_t heartbeat_ms_ = 0;
  uint16_t comm_loss_ms_ = 0;
  std::map<std::pair<uint16_t, uint8_t>, uint32_t> comm_objects_;  // PDO parameters
  double last_now_ = -1.0;
  double last_target_time_ = 0.0;  // for the 0x2000 watchdog
  double fault_reset_at_ = -1.0;   // pending fault reset (fault_reset_delay), < 0 none
  double next_heartbeat_ = -1.0;
  double next_tpdo_ = -1.0;
  Status pending_error_;  // a send failure inside HandleFrame, reported by Step
  uint64_t sdo_requests_ = 0, sdo_aborts_ = 0;
  uint64_t rpdo_accepted_ = 0, rpdo_ignored_ = 0, rejected_frames_ = 0, boot_count_ = 0;
  std::string last_error_;
};

}  // namespace intentnav::can
