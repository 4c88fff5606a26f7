#include "intentnav/sim/can/simulated_cia402_drive.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace intentnav::can {

using canopen::Cia402State;
using canopen::NmtCommand;
using canopen::NmtState;
using canopen::SdoCommand;
using canopen::SdoDirection;
using canopen::SdoMessage;

namespace {

constexpr double kRpmToRadPerSec = 2.0 * M_PI / 60.0;
constexpr uint32_t kMaxRampMs = 32767;  // ZLAC's documented 0x6083/0x6084 range
constexpr uint32_t kPdoDisabled = 0x80000000u;

// Where an object lives and how it may be accessed.
struct Entry {
  uint8_t size = 0;  // bytes
  bool writable = false;
};
enum class Lookup { kFound, kNoObject, kNoSubindex };

Lookup Find(uint16_t index, uint8_t sub, Entry* e) {
  auto one = [&](uint8_t size, bool writable) {
    if (sub != 0) return Lookup::kNoSubindex;
    *e = Entry{size, writable};
    return Lookup::kFound;
  };
  // Record with sub 0 = highest sub-index (read-only u8) and sub 1..n of one type.
  auto record = [&](uint8_t n, uint8_t size, bool writable) {
    if (sub == 0) {
      *e = Entry{1, false};
      return Lookup::kFound;
    }
    if (sub > n) return Lookup::kNoSubindex;
    *e = Entry{size, writable};
    return Lookup::kFound;
  };
  switch (index) {
    case canopen::kDeviceType:
      return one(4, false);
    case canopen::kHeartbeatProducerTime:
      return one(2, true);
    case canopen::kCommLossProtection:
      return one(2, true);
    case canopen::kErrorCode:
      return one(2, false);
    case canopen::kControlword:
      return one(2, true);
    case canopen::kStatusword:
      return one(2, false);
    case canopen::kModesOfOperation:
      return one(1, true);
    case canopen::kModesOfOperationDisplay:
      return one(1, false);
    case canopen::kVelocityActual:
      return record(2, 4, false);
    case canopen::kAccelerationTime:
      return record(2, 4, true);
    case canopen::kDecelerationTime:
      return record(2, 4, true);
    case canopen::kTargetVelocity:
      return record(2, 4, true);
    case canopen::kRpdo1Communication:
    case canopen::kTpdo1Communication:
      if (sub == 0) {
        *e = Entry{1, false};
      } else if (sub == 1) {
        *e = Entry{4, true};  // COB-ID
      } else if (sub == 2) {
        *e = Entry{1, true};  // transmission type
      } else if (sub == 5 && index == canopen::kTpdo1Communication) {
        *e = Entry{2, true};  // event timer, ms
      } else {
        return Lookup::kNoSubindex;
      }
      return Lookup::kFound;
    case canopen::kRpdo1Mapping:
    case canopen::kTpdo1Mapping:
      if (sub == 0) {
        *e = Entry{1, true};  // number of mapped objects (0 while remapping)
        return Lookup::kFound;
      }
      if (sub > 2) return Lookup::kNoSubindex;
      *e = Entry{4, true};
      return Lookup::kFound;
    default:
      return Lookup::kNoObject;
  }
}

bool IsCommObject(uint16_t index) {
  return index == canopen::kRpdo1Communication || index == canopen::kTpdo1Communication ||
         index == canopen::kRpdo1Mapping || index == canopen::kTpdo1Mapping;
}

int32_t SignExtend(uint32_t v, uint8_t size) {
  if (size >= 4) return static_cast<int32_t>(v);
  const uint32_t sign = 1u << (8 * size - 1);
  return static_cast<int32_t>((v ^ sign) - sign);
}

}  // namespace

SimulatedCia402Drive::SimulatedCia402Drive(FrameTransport* transport,
                                           const SimulatedCia402Options& options)
    : transport_(transport), opt_(options) {
  rx_.reserve(64);
  PowerOn();
}

double SimulatedCia402Drive::wheel_velocity(int channel) const {
  return actual_rpm_[channel & 1] * kRpmToRadPerSec;
}

uint32_t SimulatedCia402Drive::object(uint16_t index, uint8_t sub) const {
  auto it = comm_objects_.find({index, sub});
  return it == comm_objects_.end() ? 0 : it->second;
}

uint16_t SimulatedCia402Drive::statusword() const {
  uint16_t sw = canopen::StatusBits(state_) | canopen::kStatusRemote;
  if (state_ == Cia402State::kReadyToSwitchOn || state_ == Cia402State::kSwitchedOn ||
      state_ == Cia402State::kOperationEnabled || state_ == Cia402State::kQuickStopActive) {
    sw |= canopen::kStatusVoltageEnabled;
  }
  if (std::fabs(actual_rpm_[0] - target_rpm_[0]) < 1.0 &&
      std::fabs(actual_rpm_[1] - target_rpm_[1]) < 1.0) {
    sw |= canopen::kStatusTargetReached;
  }
  return sw;
}

void SimulatedCia402Drive::ResetApplication() {
  state_ = Cia402State::kSwitchOnDisabled;  // NotReadyToSwitchOn passes during the boot
  controlword_ = 0;
  error_code_ = 0;
  mode_ = 0;
  accel_ms_ = {0, 0};
  decel_ms_ = {0, 0};
  target_rpm_ = {0, 0};
  actual_rpm_ = {0.0, 0.0};
  comm_loss_ms_ = 0;
  fault_reset_at_ = -1.0;
}

void SimulatedCia402Drive::ResetCommunication() {
  const uint8_t n = opt_.node_id;
  heartbeat_ms_ = opt_.default_heartbeat_ms;
  comm_objects_.clear();
  comm_objects_[{canopen::kRpdo1Communication, 1}] = canopen::RpdoId(1, n);
  comm_objects_[{canopen::kRpdo1Communication, 2}] = 0xFF;
  comm_objects_[{canopen::kRpdo1Mapping, 0}] = 2;
  comm_objects_[{canopen::kRpdo1Mapping, 1}] =
      canopen::PdoMapEntry(canopen::kTargetVelocity, 1, 32);
  comm_objects_[{canopen::kRpdo1Mapping, 2}] =
      canopen::PdoMapEntry(canopen::kTargetVelocity, 2, 32);
  comm_objects_[{canopen::kTpdo1Communication, 1}] = canopen::TpdoId(1, n);
  comm_objects_[{canopen::kTpdo1Communication, 2}] = 0xFE;
  comm_objects_[{canopen::kTpdo1Communication, 5}] = 0;
  comm_objects_[{canopen::kTpdo1Mapping, 0}] = 2;
  comm_objects_[{canopen::kTpdo1Mapping, 1}] =
      canopen::PdoMapEntry(canopen::kVelocityActual, 1, 32);
  comm_objects_[{canopen::kTpdo1Mapping, 2}] =
      canopen::PdoMapEntry(canopen::kVelocityActual, 2, 32);
  nmt_ = NmtState::kBootUp;
  next_heartbeat_ = -1.0;
  next_tpdo_ = -1.0;
}

void SimulatedCia402Drive::PowerOn() {
  ResetApplication();
  ResetCommunication();
  boot_pending_ = true;
}

void SimulatedCia402Drive::SetPowered(bool on) {
  if (on == powered_) return;
  powered_ = on;
  if (on) {
    PowerOn();
  } else {
    actual_rpm_ = {0.0, 0.0};  // the sim does not model coasting
    target_rpm_ = {0, 0};
    nmt_ = NmtState::kBootUp;
  }
}

void SimulatedCia402Drive::PowerCycle() {
  SetPowered(false);
  SetPowered(true);
}

bool SimulatedCia402Drive::Operational() const { return nmt_ == NmtState::kOperational; }

Status SimulatedCia402Drive::Send(const CanFrame& f) {
  Status s = transport_->Send(f);
  if (!s.ok()) {
    last_error_ = s.message();
    if (pending_error_.ok()) pending_error_ = s;
  }
  return s;
}

void SimulatedCia402Drive::EnterFault(uint16_t code) {
  fault_reset_at_ = -1.0;
  // Fault reaction (disable the power stage) is instant here, then the fault latches.
  state_ = Cia402State::kFault;
  error_code_ = code;
  target_rpm_ = {0, 0};
  actual_rpm_ = {0.0, 0.0};
  if (nmt_ == NmtState::kOperational || nmt_ == NmtState::kPreOperational) {
    canopen::Emergency e;
    e.error_code = code;
    e.error_register = 0x01;  // generic error
    CanFrame f;
    if (canopen::EncodeEmergency(opt_.node_id, e, &f).ok()) (void)Send(f);
  }
}

void SimulatedCia402Drive::InjectFault(uint16_t code) {
  if (!powered_) return;
  EnterFault(code);
}

void SimulatedCia402Drive::LeaveFault() {
  state_ = Cia402State::kSwitchOnDisabled;
  error_code_ = 0;
  fault_reset_at_ = -1.0;
  canopen::Emergency reset;  // error code 0: "error reset / no error"
  CanFrame f;
  if (nmt_ != NmtState::kStopped && canopen::EncodeEmergency(opt_.node_id, reset, &f).ok()) {
    (void)Send(f);
  }
}

void SimulatedCia402Drive::ApplyControlword(uint16_t cw, double now) {
  const Cia402State before = state_;
  const Cia402State next = canopen::NextState(state_, cw, controlword_);
  controlword_ = cw;
  if (before == Cia402State::kFault && next != Cia402State::kFault) {
    // Real drives take a moment to clear a fault; the statusword shows Fault meanwhile.
    if (opt_.fault_reset_delay > 0.0) {
      fault_reset_at_ = now + opt_.fault_reset_delay;
    } else {
      LeaveFault();
    }
    return;
  }
  state_ = next;
  if (before == Cia402State::kOperationEnabled && state_ != Cia402State::kOperationEnabled &&
      state_ != Cia402State::kQuickStopActive) {
    target_rpm_ = {0, 0};  // a stale target must not restart the wheels on re-enable
  }
}

uint32_t SimulatedCia402Drive::ReadObject(uint16_t index, uint8_t sub, uint32_t* value,
                                          uint8_t* size) const {
  Entry e;
  const Lookup l = Find(index, sub, &e);
  if (l == Lookup::kNoObject) return canopen::kAbortNoObject;
  if (l == Lookup::kNoSubindex) return canopen::kAbortNoSubindex;
  *size = e.size;
  const int ch = sub >= 1 ? (sub - 1) & 1 : 0;
  uint32_t v = 0;
  switch (index) {
    case canopen::kDeviceType:
      v = opt_.device_type;
      break;
    case canopen::kHeartbeatProducerTime:
      v = heartbeat_ms_;
      break;
    case canopen::kCommLossProtection:
      v = comm_loss_ms_;
      break;
    case canopen::kErrorCode:
      v = error_code_;
      break;
    case canopen::kControlword:
      v = controlword_;
      break;
    case canopen::kStatusword:
      v = statusword();
      break;
    case canopen::kModesOfOperation:
    case canopen::kModesOfOperationDisplay:
      v = static_cast<uint8_t>(mode_);
      break;
    case canopen::kVelocityActual:
      v = sub == 0 ? 2
                   : static_cast<uint32_t>(static_cast<int32_t>(
                         std::lround(actual_rpm_[ch] * opt_.velocity_units_per_rpm)));
      break;
    case canopen::kAccelerationTime:
      v = sub == 0 ? 2 : accel_ms_[ch];
      break;
    case canopen::kDecelerationTime:
      v = sub == 0 ? 2 : decel_ms_[ch];
      break;
    case canopen::kTargetVelocity:
      v = sub == 0 ? 2 : static_cast<uint32_t>(target_rpm_[ch]);
      break;
    case canopen::kRpdo1Communication:
      v = sub == 0 ? 2 : object(index, sub);
      break;
    case canopen::kTpdo1Communication:
      v = sub == 0 ? 5 : object(index, sub);
      break;
    default:
      v = object(index, sub);
      break;  // PDO mapping records
  }
  *value = v;
  return 0;
}

uint32_t SimulatedCia402Drive::WriteObject(uint16_t index, uint8_t sub, uint32_t value,
                                           uint8_t size, double now) {
  Entry e;
  const Lookup l = Find(index, sub, &e);
  if (l == Lookup::kNoObject) return canopen::kAbortNoObject;
  if (l == Lookup::kNoSubindex) return canopen::kAbortNoSubindex;
  if (!e.writable) return canopen::kAbortReadOnly;
  if (size == 0) size = e.size;  // size not indicated: take the object's own
  if (size != e.size) return canopen::kAbortLengthMismatch;
  const int ch = sub >= 1 ? (sub - 1) & 1 : 0;
  switch (index) {
    case canopen::kHeartbeatProducerTime:
      heartbeat_ms_ = static_cast<uint16_t>(value);
      // The producer restarts with the new period; the first beat follows one period later.
      next_heartbeat_ = heartbeat_ms_ > 0 ? now + heartbeat_ms_ / 1000.0 : -1.0;
      return 0;
    case canopen::kCommLossProtection:
      comm_loss_ms_ = static_cast<uint16_t>(value);
      last_target_time_ = now;
      return 0;
    case canopen::kControlword:
      ApplyControlword(static_cast<uint16_t>(value), now);
      if (state_ == Cia402State::kOperationEnabled) last_target_time_ = now;
      return 0;
    case canopen::kModesOfOperation: {
      const int8_t m = static_cast<int8_t>(value);
      if (m != 1 && m != 3 && m != 4) return canopen::kAbortValueRange;  // position/vel/torque
      mode_ = m;
      return 0;
    }
    case canopen::kAccelerationTime:
    case canopen::kDecelerationTime:
      if (value > kMaxRampMs) return canopen::kAbortValueRange;
      (index == canopen::kAccelerationTime ? accel_ms_ : decel_ms_)[ch] = value;
      return 0;
    case canopen::kTargetVelocity: {
      const int32_t rpm = SignExtend(value, size);
      if (rpm > opt_.max_rpm || rpm < -opt_.max_rpm) return canopen::kAbortValueRange;
      target_rpm_[ch] = rpm;
      last_target_time_ = now;
      return 0;
    }
    default:
      break;
  }
  if (!IsCommObject(index)) return canopen::kAbortGeneral;
  const bool mapping = index == canopen::kRpdo1Mapping || index == canopen::kTpdo1Mapping;
  if (mapping && sub >= 1) {
    // CiA 301: entries change only while the mapping is disabled (sub 0 = 0), and this
    // drive's PDO layout is fixed to the two velocity channels.
    if (object(index, 0) != 0) return canopen::kAbortUnsupportedAccess;
    const uint16_t obj =
        index == canopen::kRpdo1Mapping ? canopen::kTargetVelocity : canopen::kVelocityActual;
    if (value != canopen::PdoMapEntry(obj, sub, 32)) return 0x06040041;  // cannot be mapped
  }
  if (mapping && sub == 0 && value > 2) return canopen::kAbortValueRange;
  comm_objects_[{index, sub}] = value;
  return 0;
}

Status SimulatedCia402Drive::HandleSdo(const SdoMessage& m, double now) {
  ++sdo_requests_;
  SdoMessage reply;
  if (m.command == SdoCommand::kAbort) return Status::Ok();  // client gave up: nothing to say
  uint32_t abort = 0;
  if (m.command == SdoCommand::kUploadRequest) {
    uint32_t v = 0;
    uint8_t size = 0;
    abort = ReadObject(m.index, m.subindex, &v, &size);
    reply = canopen::SdoReadReply(m.index, m.subindex, v, size);
  } else if (m.command == SdoCommand::kDownloadRequest) {
    abort = WriteObject(m.index, m.subindex, m.value, m.size, now);
    reply = canopen::SdoWriteAck(m.index, m.subindex);
  } else {
    abort = canopen::kAbortUnknownCommand;
  }
  if (abort != 0) {
    ++sdo_aborts_;
    reply = canopen::SdoAbortMessage(m.index, m.subindex, abort);
  }
  CanFrame f;
  INTENTNAV_RETURN_IF_ERROR(canopen::EncodeSdo(SdoDirection::kReply, opt_.node_id, reply, &f));
  return Send(f);
}

Status SimulatedCia402Drive::HandleFrame(const CanFrame& f, double now) {
  if (f.extended || f.remote) return Status::Ok();
  const uint8_t n = opt_.node_id;
  if (f.id == canopen::kNmtId) {
    NmtCommand c;
    uint8_t node = 0;
    INTENTNAV_RETURN_IF_ERROR(canopen::DecodeNmt(f, &c, &node));
    if (node != 0 && node != n) return Status::Ok();
    switch (c) {
      case NmtCommand::kStart:
        nmt_ = NmtState::kOperational;
        break;
      case NmtCommand::kStop:
        nmt_ = NmtState::kStopped;
        break;
      case NmtCommand::kEnterPreOperational:
        nmt_ = NmtState::kPreOperational;
        break;
      case NmtCommand::kResetNode:
        ResetApplication();
        ResetCommunication();
        boot_pending_ = true;
        break;
      case NmtCommand::kResetCommunication:
        ResetCommunication();
        boot_pending_ = true;
        break;
    }
    return Status::Ok();
  }
  if (nmt_ == NmtState::kStopped) return Status::Ok();  // only NMT is served when stopped
  if (f.id == canopen::kSdoRxBase + n) {
    SdoDirection dir;
    uint8_t node = 0;
    SdoMessage m;
    Status s = canopen::DecodeSdo(f, &dir, &node, &m);
    if (!s.ok()) {
      // An unknown specifier still deserves the protocol's answer; a short frame does not.
      if (s.code() == StatusCode::kInvalidArgument && f.dlc == 8) {
        CanFrame abort;
        const uint16_t index = static_cast<uint16_t>(f.data[1] | (f.data[2] << 8));
        if (canopen::EncodeSdo(
                SdoDirection::kReply, n,
                canopen::SdoAbortMessage(index, f.data[3], canopen::kAbortUnknownCommand), &abort)
                .ok()) {
          ++sdo_aborts_;
          (void)Send(abort);
        }
      }
      return s;
    }
    return HandleSdo(m, now);
  }
  if (f.id == canopen::RpdoId(1, n)) {
    uint8_t node = 0;
    canopen::ChannelPair rpm;
    INTENTNAV_RETURN_IF_ERROR(canopen::DecodeTargetVelocity(f, &node, &rpm));
    const bool pdo_enabled = (object(canopen::kRpdo1Communication, 1) & kPdoDisabled) == 0 &&
                             object(canopen::kRpdo1Mapping, 0) == 2;
    if (!Operational() || !pdo_enabled || state_ != Cia402State::kOperationEnabled) {
      ++rpdo_ignored_;
      return Status::Ok();
    }
    if (rpm.ch1 > opt_.max_rpm || rpm.ch1 < -opt_.max_rpm || rpm.ch2 > opt_.max_rpm ||
        rpm.ch2 < -opt_.max_rpm) {
      return Status(StatusCode::kInvalidArgument,
                    "simulated cia402 node " + std::to_string(n) + ": RPDO1 target velocity " +
                        std::to_string(rpm.ch1) + "/" + std::to_string(rpm.ch2) + " rpm beyond +-" +
                        std::to_string(opt_.max_rpm) + " in " + ToString(f));
    }
    target_rpm_ = {rpm.ch1, rpm.ch2};
    last_target_time_ = now;
    ++rpdo_accepted_;
    return Status::Ok();
  }
  return Status::Ok();  // other nodes' traffic, SYNC, heartbeats: not for us
}

Status SimulatedCia402Drive::Step(double now, double dt) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "simulated cia402: transport is null");
  }
  if (!std::isfinite(now) || !std::isfinite(dt) || dt < 0.0) {
    return Status(StatusCode::kInvalidArgument,
                  "simulated cia402: now and dt must be finite, dt >= 0");
  }
  if (last_now_ >= 0.0 && now < last_now_) {
    return Status(StatusCode::kTimeBackwards, "simulated cia402: time went backwards");
  }
  last_now_ = now;
  pending_error_ = Status::Ok();
  rx_.clear();
  Status first_error = transport_->Receive(&rx_);
  if (!powered_) return first_error;  // frames to a dead node vanish

  if (boot_pending_) {
    // Initialisation done: boot-up message, then pre-operational (CiA 301).
    boot_pending_ = false;
    ++boot_count_;
    CanFrame boot;
    if (canopen::EncodeHeartbeat(opt_.node_id, NmtState::kBootUp, &boot).ok()) (void)Send(boot);
    nmt_ = NmtState::kPreOperational;
    if (heartbeat_ms_ > 0) next_heartbeat_ = now + heartbeat_ms_ / 1000.0;
  }

  for (const CanFrame& f : rx_) {
    Status s = HandleFrame(f, now);
    if (!s.ok()) {
      ++rejected_frames_;
      last_error_ = s.message();
      if (first_error.ok()) first_error = s;
    }
    if (boot_pending_) break;  // an NMT reset drops the rest of the queue
  }

  if (fault_reset_at_ >= 0.0 && now + 1e-9 >= fault_reset_at_ && state_ == Cia402State::kFault) {
    LeaveFault();
  }

  // ZLAC communication-loss protection: no target velocity for 0x2000 ms -> fault + stop.
  if (comm_loss_ms_ > 0 && state_ == Cia402State::kOperationEnabled &&
      now - last_target_time_ > comm_loss_ms_ / 1000.0 + 1e-9) {
    EnterFault(opt_.comm_loss_fault_code);
  }

  for (int ch = 0; ch < 2; ++ch) {
    double target = 0.0;
    if (state_ == Cia402State::kOperationEnabled && mode_ == canopen::kModeProfileVelocity) {
      target = target_rpm_[ch];
    }
    const double a = actual_rpm_[ch];
    const bool slowing = (a > 0.0 && target < a) || (a < 0.0 && target > a);
    const uint32_t ms = slowing ? decel_ms_[ch] : accel_ms_[ch];
    double next = target;
    if (ms > 0) {
      const double step = opt_.rated_rpm / (ms / 1000.0) * dt;
      next = a + std::clamp(target - a, -step, step);
      // Ramping down through zero switches from the decel to the accel ramp.
      if (slowing && ((a > 0.0 && next < 0.0) || (a < 0.0 && next > 0.0))) next = 0.0;
    }
    angle_[ch] += 0.5 * (a + next) * kRpmToRadPerSec * dt;  // trapezoid: exact for ramps
    actual_rpm_[ch] = next;
  }

  if (heartbeat_ms_ > 0 && next_heartbeat_ >= 0.0 && now + 1e-9 >= next_heartbeat_) {
    CanFrame hb;
    if (canopen::EncodeHeartbeat(opt_.node_id, nmt_, &hb).ok()) (void)Send(hb);
    const double period = heartbeat_ms_ / 1000.0;
    next_heartbeat_ = now - next_heartbeat_ > period ? now + period : next_heartbeat_ + period;
  }

  const bool tpdo_enabled = (object(canopen::kTpdo1Communication, 1) & kPdoDisabled) == 0 &&
                            object(canopen::kTpdo1Mapping, 0) == 2;
  if (Operational() && tpdo_enabled) {
    const uint32_t timer_ms = object(canopen::kTpdo1Communication, 5);
    const double period = timer_ms > 0 ? timer_ms / 1000.0 : opt_.tpdo_period;
    if (next_tpdo_ < 0.0 || now + 1e-9 >= next_tpdo_) {
      canopen::ChannelPair raw;
      raw.ch1 = static_cast<int32_t>(std::lround(actual_rpm_[0] * opt_.velocity_units_per_rpm));
      raw.ch2 = static_cast<int32_t>(std::lround(actual_rpm_[1] * opt_.velocity_units_per_rpm));
      CanFrame f;
      if (canopen::EncodeActualVelocity(opt_.node_id, raw, &f).ok()) (void)Send(f);
      next_tpdo_ =
          (next_tpdo_ < 0.0 || now - next_tpdo_ > period) ? now + period : next_tpdo_ + period;
    }
  } else {
    next_tpdo_ = -1.0;
  }
  if (first_error.ok() && !pending_error_.ok()) first_error = pending_error_;
  return first_error;
}

}  // namespace intentnav::can
