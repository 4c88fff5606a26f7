#include "intentnav/can/cia402_mecanum_driver.h"

#include <cmath>
#include <cstdio>

namespace intentnav::can {

using canopen::Cia402State;
using canopen::NmtCommand;
using canopen::NmtState;

namespace {

constexpr double kRadPerSecToRpm = 60.0 / (2.0 * M_PI);
const char* const kWheelNames[4] = {"FL", "FR", "RL", "RR"};

std::string Hex(uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

std::string NodeName(uint8_t id) { return "node " + std::to_string(id); }

bool IsBusDown(const FrameTransport* t) {
  const BusState s = t->Health().state;
  return s == BusState::kBusOff || s == BusState::kClosed;
}

}  // namespace

Cia402MecanumDriver::Cia402MecanumDriver(FrameTransport* transport,
                                         const Cia402MecanumOptions& options)
    : transport_(transport),
      opt_(options),
      kinematics_(options.kinematics),
      nodes_{{Node(transport, options.front_node, options.sdo),
              Node(transport, options.rear_node, options.sdo)}} {
  rx_.reserve(64);
}

void Cia402MecanumDriver::ForgetFeedback() {
  // The next twist starts a new integration: nothing is held across the silence.
  last_feedback_stamp_ = -1.0;
  status_.feedback.measured = BodyTwist{};
  for (Node& n : nodes_) n.new_sample = false;
}

Cia402MecanumDriver::Node* Cia402MecanumDriver::FindNode(uint8_t id) {
  for (Node& n : nodes_) {
    if (n.id == id) return &n;
  }
  return nullptr;
}

void Cia402MecanumDriver::StartAll(bool fault_reset, double now) {
  want_enabled_ = true;
  status_.state = DriverState::kEnabling;
  status_.fault.clear();
  status_.fault_code = 0;
  for (Node& n : nodes_) StartSequence(&n, fault_reset, now);
}

Status Cia402MecanumDriver::AdvanceAll(double now) {
  Status first;
  for (Node& n : nodes_) {
    Status s = Advance(&n, now);
    if (s.ok()) s = n.sdo.Poll(now);  // first request out now, not at the next Poll
    if (first.ok() && !s.ok()) first = s;
  }
  return first;
}

Status Cia402MecanumDriver::Enable(double now) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "cia402 mecanum: transport is null");
  }
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions());
  if (IsBusDown(transport_)) {
    return Status(StatusCode::kNotReady, "cia402 mecanum: transport " +
                                             std::string(transport_->name()) +
                                             " is down: " + transport_->Health().last_error);
  }
  status_.feedback = DriverFeedback{};
  odometry_.Reset();
  last_feedback_stamp_ = -1.0;
  for (Node& n : nodes_) n.has_feedback = false;
  StartAll(false, now);
  return AdvanceAll(now);
}

void Cia402MecanumDriver::FailEnable(Node* n, const Status& why, double now, Status* first_error) {
  for (Node& m : nodes_) m.active = false;
  const Status s(why.code(),
                 "cia402 mecanum: enable of " + NodeName(n->id) + " failed: " + why.message());
  last_error_ = s.message();
  if (first_error != nullptr && first_error->ok()) *first_error = s;
  if (why.code() == StatusCode::kIo || why.code() == StatusCode::kInvalidArgument) {
    status_.state = DriverState::kFault;  // the drive answered and refused: a real fault
    status_.fault = s.message();
  } else {
    status_.state = DriverState::kDisconnected;  // no answer / cannot send
  }
  (void)SendStop(now);
}

void Cia402MecanumDriver::EnterFault(Node* n, const std::string& why, uint32_t code, bool read_code,
                                     double now) {
  for (Node& m : nodes_) m.active = false;
  if (status_.state != DriverState::kFault) {
    status_.state = DriverState::kFault;
    status_.fault = NodeName(n->id) + " " + why;
    status_.fault_code = code;
  } else if (status_.fault_code == 0 && code != 0) {
    status_.fault_code = code;
  }
  ForgetFeedback();
  if (read_code) (void)n->sdo.Read(canopen::kErrorCode, 0, kTagFaultCode);
  (void)SendStop(now);  // the other drive must not keep the last target
}

void Cia402MecanumDriver::OnReboot(Node* n, const char* how, double now, Status* first_error) {
  n->heartbeat_armed = false;
  n->seen_operational = false;
  n->done = false;
  if (!want_enabled_) return;
  if (status_.state == DriverState::kEnabling) {
    // Mid-sequence reboot: the node forgot what it was told; start its chain over.
    if (n->active && n->writes_acked > 0) StartSequence(n, false, now);
    return;
  }
  if (status_.state != DriverState::kReady) return;  // a latched fault stays latched
  ++power_cycles_;
  (void)SendStop(now);
  last_error_ = "cia402 mecanum: " + NodeName(n->id) + " power-cycled (" + how + ")";
  if (opt_.auto_reenable) {
    status_.state = DriverState::kEnabling;
    StartSequence(n, false, now);
  } else {
    want_enabled_ = false;
    status_.state = DriverState::kDisconnected;
    for (Node& m : nodes_) m.heartbeat_armed = false;
    const Status s(StatusCode::kNotReady, last_error_ + ": call Enable()");
    if (first_error->ok()) *first_error = s;
  }
}

Status Cia402MecanumDriver::Advance(Node* n, double now) {
  while (n->active && n->step < n->steps.size()) {
    const Step& st = n->steps[n->step];
    if (st.kind == Step::kNmt) {
      CanFrame f;
      INTENTNAV_RETURN_IF_ERROR(canopen::EncodeNmt(st.nmt, n->id, &f));
      Status s = transport_->Send(f);
      if (!s.ok()) {
        Status first;
        FailEnable(n, s, now, &first);
        return first;
      }
      if (st.nmt == NmtCommand::kStart) n->start_sent = true;
      ++n->step;
      n->step_start = now;
      continue;
    }
    if (n->waiting) return Status::Ok();
    Status s = st.kind == Step::kWrite
                   ? n->sdo.Write(st.index, st.subindex, st.value, st.size, kTagEnable, &n->txn)
                   : n->sdo.Read(canopen::kStatusword, 0, kTagEnable, &n->txn);
    if (!s.ok()) {
      Status first;
      FailEnable(n, s, now, &first);
      return first;
    }
    n->waiting = true;
    return Status::Ok();
  }
  if (n->active && n->step >= n->steps.size()) {
    n->active = false;
    n->done = true;
    n->next_status_poll = now + opt_.status_poll_period;
    bool all = true;
    for (const Node& m : nodes_) all = all && m.done;
    if (all && status_.state == DriverState::kEnabling) {
      status_.state = DriverState::kReady;
      status_.fault.clear();
      ++enables_completed_;
      // Each drive's TPDO freshness counts from here (older samples are from before).
      for (Node& m : nodes_) m.feedback_since = now;
      (void)SendStop(now);  // start from a defined zero target
    }
  }
  return Status::Ok();
}

void Cia402MecanumDriver::HandleResult(Node* n, const SdoResult& r, double now,
                                       Status* first_error) {
  if (r.tag == kTagFaultCode) {
    if (r.status.ok() && r.value != 0 && status_.state == DriverState::kFault) {
      status_.fault_code = r.value;
      status_.fault += " (0x603F = " + Hex(r.value, 4) + ")";
    }
    return;
  }
  if (r.tag == kTagStatusPoll) {
    if (!r.status.ok()) {
      // Liveness is the heartbeat's job; a lost status read alone changes nothing.
      last_error_ = r.status.message();
      if (first_error->ok() && r.status.code() != StatusCode::kInternal) *first_error = r.status;
      return;
    }
    if (status_.state != DriverState::kReady) return;
    const uint16_t sw = static_cast<uint16_t>(r.value);
    const Cia402State st = canopen::DecodeStatusword(sw);
    if (st == Cia402State::kFault || st == Cia402State::kFaultReactionActive) {
      EnterFault(n, "statusword " + Hex(sw, 4) + " (" + canopen::Cia402StateName(st) + ")", 0, true,
                 now);
    } else if (st != Cia402State::kOperationEnabled) {
      EnterFault(n,
                 "left OperationEnabled: statusword " + Hex(sw, 4) + " (" +
                     canopen::Cia402StateName(st) + ")",
                 0, false, now);
    }
    return;
  }
  if (r.tag == kTagVelocity || r.tag == kTagDisable) {
    if (!r.status.ok() && r.status.code() != StatusCode::kInternal) {
      last_error_ = r.status.message();
      if (first_error->ok()) *first_error = r.status;
    }
    return;
  }
  // kTagEnable: only the current step's transaction matters.
  if (!n->active || !n->waiting || r.id != n->txn) return;
  n->waiting = false;
  if (!r.status.ok()) {
    FailEnable(n, r.status, now, first_error);
    return;
  }
  const Step& st = n->steps[n->step];
  if (st.kind == Step::kWrite) {
    if (st.index == canopen::kHeartbeatProducerTime) {
      n->heartbeat_armed = true;  // the consumer starts counting from the acknowledgement
      n->last_heartbeat = now;
    }
    ++n->writes_acked;
    if (st.index == canopen::kControlword) n->last_controlword = static_cast<uint16_t>(st.value);
    ++n->step;
    n->step_start = now;
    return;
  }
  const uint16_t sw = static_cast<uint16_t>(r.value);
  const Cia402State state = canopen::DecodeStatusword(sw);
  const bool fault = state == Cia402State::kFault || state == Cia402State::kFaultReactionActive;
  if (fault && !(st.tolerate_fault && now - n->step_start <= opt_.state_timeout)) {
    EnterFault(
        n, "statusword " + Hex(sw, 4) + " (" + canopen::Cia402StateName(state) + ") during enable",
        0, true, now);
    return;
  }
  if (!fault && (st.expect == Cia402State::kUnknown || state == st.expect)) {
    ++n->step;
    n->step_start = now;
    return;
  }
  if (!fault && now - n->step_start > opt_.state_timeout) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.3g s", opt_.state_timeout);
    FailEnable(n,
               Status(StatusCode::kTimeout,
                      "statusword " + Hex(sw, 4) + " (" + canopen::Cia402StateName(state) +
                          ") did not reach " + canopen::Cia402StateName(st.expect) + " within " +
                          limit + " after controlword " + Hex(n->last_controlword, 2)),
               now, first_error);
  }
  // else: not there yet; Advance() reads the statusword again
}

Status Cia402MecanumDriver::HandleFrame(const CanFrame& f, double now, Status* first_error) {
  if (f.extended || f.remote) return Status::Ok();
  for (Node& n : nodes_) {
    Status err;
    if (n.sdo.HandleFrame(f, now, &err)) return err;
  }
  const uint32_t id = f.id;
  if (id > canopen::kHeartbeatBase && id <= canopen::kHeartbeatBase + canopen::kMaxNodeId) {
    Node* n = FindNode(static_cast<uint8_t>(id - canopen::kHeartbeatBase));
    if (n == nullptr) return Status::Ok();
    uint8_t node = 0;
    NmtState state;
    INTENTNAV_RETURN_IF_ERROR(canopen::DecodeHeartbeat(f, &node, &state));
    n->last_heartbeat = now;
    if (state == NmtState::kBootUp) {
      OnReboot(n, "boot-up message", now, first_error);
    } else if (state == NmtState::kOperational) {
      if (n->start_sent) n->seen_operational = true;
    } else if ((n->seen_operational || n->done) && state == NmtState::kPreOperational) {
      // Once the node finished its chain, a pre-op beat produced before NMT start has long
      // arrived (the drive's later SDO replies queue behind it): this one means a reboot.
      OnReboot(n, "pre-operational heartbeat after operational", now, first_error);
    } else if (n->start_sent && state == NmtState::kStopped &&
               (status_.state == DriverState::kReady || status_.state == DriverState::kEnabling)) {
      n->start_sent = false;
      EnterFault(n, "was NMT-stopped by another master (heartbeat state stopped)", 0, false, now);
    }
    return Status::Ok();
  }
  if (id > canopen::kEmcyBase && id <= canopen::kEmcyBase + canopen::kMaxNodeId) {
    Node* n = FindNode(static_cast<uint8_t>(id - canopen::kEmcyBase));
    if (n == nullptr) return Status::Ok();
    uint8_t node = 0;
    canopen::Emergency e;
    INTENTNAV_RETURN_IF_ERROR(canopen::DecodeEmergency(f, &node, &e));
    if (e.error_code == 0) return Status::Ok();  // "error reset": the fault cleared
    if (status_.state == DriverState::kReady || status_.state == DriverState::kEnabling) {
      EnterFault(
          n, "EMCY " + Hex(e.error_code, 4) + " (error register " + Hex(e.error_register, 2) + ")",
          e.error_code, true, now);
    }
    return Status::Ok();
  }
  for (Node& n : nodes_) {
    if (id != canopen::TpdoId(1, n.id)) continue;
    uint8_t node = 0;
    canopen::ChannelPair raw;
    INTENTNAV_RETURN_IF_ERROR(canopen::DecodeActualVelocity(f, &node, &raw));
    n.raw = raw;
    n.has_feedback = true;
    n.new_sample = true;
    n.feedback_since = now;
    ApplyFeedback(now);
    return Status::Ok();
  }
  return Status::Ok();  // other nodes' traffic
}

void Cia402MecanumDriver::ApplyFeedback(double now) {
  Node& front = nodes_[0];
  Node& rear = nodes_[1];
  // A twist needs a new sample from each drive, each used once: with one drive silent no
  // twist is formed, so odometry never integrates its last wheel speeds.
  if (!front.new_sample || !rear.new_sample) return;
  front.new_sample = rear.new_sample = false;
  auto channel = [](const canopen::ChannelPair& p, uint8_t ch) { return ch == 1 ? p.ch1 : p.ch2; };
  const int32_t raw[4] = {
      channel(front.raw, opt_.front_left_channel), channel(front.raw, opt_.front_right_channel),
      channel(rear.raw, opt_.rear_left_channel), channel(rear.raw, opt_.rear_right_channel)};
  for (int i = 0; i < 4; ++i) {
    wheel_speed_[i] = raw[i] * opt_.feedback_rpm_per_unit / kRadPerSecToRpm / opt_.gear_ratio;
  }
  BodyTwist measured;
  if (!kinematics_.Forward(wheel_speed_, &measured).ok()) return;
  DriverFeedback& fb = status_.feedback;
  // The previous twist held since the previous sample (as the Agilex driver integrates).
  if (last_feedback_stamp_ >= 0.0 && now >= last_feedback_stamp_) {
    (void)odometry_.IntegrateTwist(fb.measured, now - last_feedback_stamp_);
  }
  last_feedback_stamp_ = now;
  fb.measured = measured;
  fb.valid = true;
  fb.stamp = now;
  ++fb.frames;
  fb.odometry = odometry_.pose();
}

Status Cia402MecanumDriver::Poll(double now) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "cia402 mecanum: transport is null");
  }
  Status first;
  rx_.clear();
  Status rs = transport_->Receive(&rx_);
  if (!rs.ok()) first = rs;
  for (const CanFrame& f : rx_) {
    Status s = HandleFrame(f, now, &first);
    if (!s.ok()) {
      ++status_.feedback.rejected;
      last_error_ = s.message();
      if (first.ok()) first = s;
    }
  }
  for (Node& n : nodes_) {
    SdoResult r;
    while (n.sdo.PopResult(&r)) HandleResult(&n, r, now, &first);
  }
  for (Node& n : nodes_) {
    Status s = Advance(&n, now);
    if (!s.ok() && first.ok()) first = s;
  }
  const bool watching =
      status_.state == DriverState::kReady || status_.state == DriverState::kEnabling;
  for (Node& n : nodes_) {
    if (watching && n.heartbeat_armed && now - n.last_heartbeat > heartbeat_timeout() + 1e-9) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "heartbeat lost (none for %.3f s, timeout %.3f s)",
                    now - n.last_heartbeat, heartbeat_timeout());
      n.heartbeat_armed = false;
      for (Node& m : nodes_) {
        m.sdo.Cancel(now);  // nothing useful will come back from a dead node
        SdoResult dropped;
        while (m.sdo.PopResult(&dropped)) {
        }
      }
      EnterFault(&n, buf, 0, false, now);  // after the cancel: its stop must go out
    }
    if (status_.state == DriverState::kReady && now - n.feedback_since > feedback_timeout()) {
      char buf[112];
      std::snprintf(buf, sizeof buf, "wheel feedback (TPDO1) silent for %.3f s (timeout %.3f s)",
                    now - n.feedback_since, feedback_timeout());
      EnterFault(&n, buf, 0, false, now);  // stops both drives
    }
    if (status_.state == DriverState::kReady && now >= n.next_status_poll) {
      n.next_status_poll = now + opt_.status_poll_period;
      if (n.sdo.pending() < 2) (void)n.sdo.Read(canopen::kStatusword, 0, kTagStatusPoll);
    }
  }
  for (Node& n : nodes_) {
    Status s = n.sdo.Poll(now);
    if (!s.ok() && first.ok()) first = s;
  }
  if (IsBusDown(transport_) && status_.state != DriverState::kDisconnected) {
    status_.state = DriverState::kFault;
    status_.fault = "CAN bus down: " + transport_->Health().last_error;
    for (Node& m : nodes_) m.active = false;
  }
  status_.feedback.odometry = odometry_.pose();
  return first;
}

Status Cia402MecanumDriver::SendVelocity(const BodyTwist& twist, double now) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "cia402 mecanum: transport is null");
  }
  if (status_.state != DriverState::kReady) {
    return Status(StatusCode::kNotReady, std::string("cia402 mecanum: not ready (") +
                                             DriverStateName(status_.state) + ")");
  }
  std::array<double, 4> wheels{};
  INTENTNAV_RETURN_IF_ERROR(kinematics_.Inverse(twist, &wheels));
  std::array<int32_t, 4> rpm{};
  for (int i = 0; i < 4; ++i) {
    const double r = std::round(wheels[i] * kRadPerSecToRpm * opt_.gear_ratio);
    if (!(std::fabs(r) <= opt_.max_rpm)) {
      return Status(StatusCode::kInvalidArgument,
                    std::string("cia402 mecanum: wheel ") + kWheelNames[i] + " would need " +
                        std::to_string(static_cast<long long>(r)) + " rpm, beyond max_rpm " +
                        std::to_string(opt_.max_rpm) + " (limit the twist first)");
    }
    rpm[i] = static_cast<int32_t>(r);
  }
  canopen::ChannelPair front, rear;
  (opt_.front_left_channel == 1 ? front.ch1 : front.ch2) = rpm[kFrontLeft];
  (opt_.front_right_channel == 1 ? front.ch1 : front.ch2) = rpm[kFrontRight];
  (opt_.rear_left_channel == 1 ? rear.ch1 : rear.ch2) = rpm[kRearLeft];
  (opt_.rear_right_channel == 1 ? rear.ch1 : rear.ch2) = rpm[kRearRight];
  const canopen::ChannelPair pairs[2] = {front, rear};
  for (int i = 0; i < 2; ++i) {
    Node& n = nodes_[i];
    if (opt_.velocity_path == Cia402VelocityPath::kSdo) {
      INTENTNAV_RETURN_IF_ERROR(n.sdo.WriteLatest(
          canopen::kTargetVelocity, 1, static_cast<uint32_t>(pairs[i].ch1), 4, kTagVelocity));
      INTENTNAV_RETURN_IF_ERROR(n.sdo.WriteLatest(
          canopen::kTargetVelocity, 2, static_cast<uint32_t>(pairs[i].ch2), 4, kTagVelocity));
      INTENTNAV_RETURN_IF_ERROR(n.sdo.Poll(now));
    } else {
      CanFrame f;
      INTENTNAV_RETURN_IF_ERROR(canopen::EncodeTargetVelocity(n.id, pairs[i], &f));
      INTENTNAV_RETURN_IF_ERROR(transport_->Send(f));
    }
  }
  last_rpm_ = rpm;
  return Status::Ok();
}

Status Cia402MecanumDriver::SendStop(double now) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "cia402 mecanum: transport is null");
  }
  Status first;
  for (Node& n : nodes_) {
    Status s;
    if (opt_.velocity_path == Cia402VelocityPath::kSdo) {
      s = n.sdo.WriteLatest(canopen::kTargetVelocity, 1, 0, 4, kTagVelocity);
      if (s.ok()) s = n.sdo.WriteLatest(canopen::kTargetVelocity, 2, 0, 4, kTagVelocity);
      if (s.ok()) s = n.sdo.Poll(now);
    } else {
      CanFrame f;
      s = canopen::EncodeTargetVelocity(n.id, canopen::ChannelPair{}, &f);
      if (s.ok()) s = transport_->Send(f);
    }
    if (!s.ok() && first.ok()) first = s;
  }
  last_rpm_ = {0, 0, 0, 0};
  return first;
}

Status Cia402MecanumDriver::ClearFault(double now) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "cia402 mecanum: transport is null");
  }
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions());
  if (IsBusDown(transport_)) {
    return Status(StatusCode::kNotReady,
                  "cia402 mecanum: transport is down: " + transport_->Health().last_error);
  }
  StartAll(true, now);
  return AdvanceAll(now);
}

Status Cia402MecanumDriver::Disable(double now) {
  if (transport_ == nullptr) {
    return Status(StatusCode::kNullArgument, "cia402 mecanum: transport is null");
  }
  Status first = SendStop(now);
  want_enabled_ = false;
  status_.state = DriverState::kDisconnected;
  status_.fault.clear();
  for (Node& n : nodes_) {
    n.active = false;
    n.done = false;
    n.heartbeat_armed = false;
    Status s =
        n.sdo.Write(canopen::kControlword, 0, canopen::controlword::kShutdown, 2, kTagDisable);
    if (s.ok()) s = n.sdo.Poll(now);  // the SDO goes out before the NMT command below
    CanFrame f;
    if (s.ok()) s = canopen::EncodeNmt(NmtCommand::kEnterPreOperational, n.id, &f);
    if (s.ok()) s = transport_->Send(f);
    if (!s.ok() && first.ok()) first = s;
  }
  return first;
}

DriverStatus Cia402MecanumDriver::status() const { return status_; }

}  // namespace intentnav::can
