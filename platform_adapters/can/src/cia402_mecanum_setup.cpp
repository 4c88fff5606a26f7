// Cia402MecanumDriver's setup half: the option checks and the enable chain each drive runs
// (NMT pre-operational, optional fault reset, PDO mapping, mode and ramps, heartbeat, NMT
// start, controlword 0x06 -> 0x07 -> 0x0F with a statusword check after each).
#include <cmath>
#include <cstdio>

#include "intentnav/can/cia402_mecanum_driver.h"

namespace intentnav::can {

using canopen::Cia402State;
using canopen::NmtCommand;

namespace {

constexpr uint32_t kPdoDisabled = 0x80000000u;
const char* const kWheelNames[4] = {"FL", "FR", "RL", "RR"};

}  // namespace

double Cia402MecanumDriver::feedback_timeout() const {
  return opt_.feedback_timeout > 0.0 ? opt_.feedback_timeout : 5.0 * opt_.tpdo_period_ms / 1000.0;
}

double Cia402MecanumDriver::heartbeat_timeout() const {
  return opt_.heartbeat_timeout > 0.0 ? opt_.heartbeat_timeout
                                      : 3.0 * opt_.heartbeat_period_ms / 1000.0;
}

Status Cia402MecanumDriver::ValidateOptions() const {
  auto bad = [](const std::string& why) {
    return Status(StatusCode::kInvalidArgument, "cia402 mecanum: " + why);
  };
  for (uint8_t n : {opt_.front_node, opt_.rear_node}) {
    if (n < 1 || n > canopen::kMaxNodeId) {
      return bad("node id " + std::to_string(n) + " outside 1..127");
    }
  }
  if (opt_.front_node == opt_.rear_node) return bad("front_node and rear_node are equal");
  const uint8_t ch[4] = {opt_.front_left_channel, opt_.front_right_channel, opt_.rear_left_channel,
                         opt_.rear_right_channel};
  for (int i = 0; i < 4; ++i) {
    if (ch[i] != 1 && ch[i] != 2) {
      return bad(std::string(kWheelNames[i]) + " channel must be 1 or 2, got " +
                 std::to_string(ch[i]));
    }
  }
  if (ch[0] == ch[1]) return bad("FL and FR use the same front channel");
  if (ch[2] == ch[3]) return bad("RL and RR use the same rear channel");
  INTENTNAV_RETURN_IF_ERROR(kinematics_.Validate());
  if (!std::isfinite(opt_.gear_ratio) || opt_.gear_ratio <= 0.0) return bad("gear_ratio <= 0");
  if (opt_.max_rpm <= 0) return bad("max_rpm must be > 0");
  if (!std::isfinite(opt_.feedback_rpm_per_unit) || opt_.feedback_rpm_per_unit <= 0.0) {
    return bad("feedback_rpm_per_unit must be > 0");
  }
  if (!std::isfinite(opt_.feedback_timeout) || opt_.feedback_timeout < 0.0) {
    return bad("feedback_timeout must be >= 0");
  }
  if (opt_.tpdo_period_ms == 0 && opt_.feedback_timeout == 0.0) {
    return bad("feedback_timeout must be > 0 when tpdo_period_ms is 0");
  }
  if (opt_.heartbeat_period_ms == 0) {
    return bad("heartbeat_period_ms must be > 0 (loss of a drive is detected by heartbeat)");
  }
  if (!std::isfinite(opt_.heartbeat_timeout) || opt_.heartbeat_timeout < 0.0) {
    return bad("heartbeat_timeout must be >= 0");
  }
  if (opt_.heartbeat_timeout > 0.0 && opt_.heartbeat_timeout <= opt_.heartbeat_period_ms / 1e3) {
    return bad("heartbeat_timeout must exceed the heartbeat period");
  }
  if (!(opt_.sdo.timeout > 0.0) || opt_.sdo.retries < 0) return bad("sdo timeout/retries");
  if (!(opt_.state_timeout > 0.0) || !(opt_.status_poll_period > 0.0)) {
    return bad("state_timeout and status_poll_period must be > 0");
  }
  return Status::Ok();
}

void Cia402MecanumDriver::StartSequence(Node* n, bool fault_reset, double now) {
  using K = Step::Kind;
  auto nmt = [](NmtCommand c) {
    Step s;
    s.kind = K::kNmt;
    s.nmt = c;
    return s;
  };
  auto write = [](uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
    Step s;
    s.kind = K::kWrite;
    s.index = index;
    s.subindex = sub;
    s.value = value;
    s.size = size;
    return s;
  };
  auto expect = [](Cia402State state) {
    Step s;
    s.kind = K::kExpect;
    s.expect = state;
    return s;
  };
  n->sdo.Cancel(now);
  while (true) {  // drop what Cancel() reported: those transactions belong to the old run
    SdoResult r;
    if (!n->sdo.PopResult(&r)) break;
  }
  std::vector<Step>& s = n->steps;
  s.clear();
  // Pre-operational first: PDOs stop while the drive is reconfigured, SDO keeps working.
  s.push_back(nmt(NmtCommand::kEnterPreOperational));
  if (fault_reset) {
    s.push_back(write(canopen::kControlword, 0, canopen::controlword::kFaultReset, 2));
  }
  // A latched fault ends the enable here; after a reset the drive gets state_timeout to
  // leave Fault (real drives take a few ms), re-reading the statusword meanwhile.
  Step check = expect(Cia402State::kUnknown);
  check.tolerate_fault = fault_reset;
  s.push_back(check);
  if (opt_.configure_pdo_mapping) {
    // CiA 301 order: disable the PDO, zero the map count, write entries, restore both.
    const uint32_t rpdo = canopen::RpdoId(1, n->id), tpdo = canopen::TpdoId(1, n->id);
    // Both channels of `object` (sub 1 and 2, 32 bit) into the PDO mapping at `mapping`.
    auto map_channels = [&](uint16_t mapping, uint16_t object) {
      s.push_back(write(mapping, 0, 0, 1));
      s.push_back(write(mapping, 1, canopen::PdoMapEntry(object, 1, 32), 4));
      s.push_back(write(mapping, 2, canopen::PdoMapEntry(object, 2, 32), 4));
      s.push_back(write(mapping, 0, 2, 1));
    };
    s.push_back(write(canopen::kRpdo1Communication, 1, rpdo | kPdoDisabled, 4));
    map_channels(canopen::kRpdo1Mapping, canopen::kTargetVelocity);
    s.push_back(write(canopen::kRpdo1Communication, 1, rpdo, 4));
    s.push_back(write(canopen::kTpdo1Communication, 1, tpdo | kPdoDisabled, 4));
    s.push_back(write(canopen::kTpdo1Communication, 2, 0xFF, 1));  // event-driven
    s.push_back(write(canopen::kTpdo1Communication, 5, opt_.tpdo_period_ms, 2));
    map_channels(canopen::kTpdo1Mapping, canopen::kVelocityActual);
    s.push_back(write(canopen::kTpdo1Communication, 1, tpdo, 4));
  }
  s.push_back(
      write(canopen::kModesOfOperation, 0, static_cast<uint8_t>(canopen::kModeProfileVelocity), 1));
  for (uint8_t sub : opt_.ramp_subindices) {
    s.push_back(write(canopen::kAccelerationTime, sub, opt_.acceleration_ms, 4));
    s.push_back(write(canopen::kDecelerationTime, sub, opt_.deceleration_ms, 4));
  }
  if (opt_.comm_loss_ms > 0) {
    s.push_back(write(canopen::kCommLossProtection, 0, opt_.comm_loss_ms, 2));
  }
  s.push_back(write(canopen::kHeartbeatProducerTime, 0, opt_.heartbeat_period_ms, 2));
  s.push_back(nmt(NmtCommand::kStart));
  s.push_back(write(canopen::kControlword, 0, canopen::controlword::kShutdown, 2));
  s.push_back(expect(Cia402State::kReadyToSwitchOn));
  s.push_back(write(canopen::kControlword, 0, canopen::controlword::kSwitchOn, 2));
  s.push_back(expect(Cia402State::kSwitchedOn));
  s.push_back(write(canopen::kControlword, 0, canopen::controlword::kEnableOperation, 2));
  s.push_back(expect(Cia402State::kOperationEnabled));
  n->step = 0;
  n->active = true;
  n->waiting = false;
  n->done = false;
  n->step_start = now;
  n->heartbeat_armed = false;  // re-armed once 0x1017 is (re)written
  n->start_sent = false;
  n->seen_operational = false;
  n->writes_acked = 0;
}

}  // namespace intentnav::can
