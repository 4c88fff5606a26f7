#include "intentnav/can/canopen_protocol.h"

#include <cstdio>

namespace intentnav::can::canopen {
namespace {

void PutU16(CanFrame* f, int at, uint16_t v) {
  f->data[at] = static_cast<uint8_t>(v & 0xFF);
  f->data[at + 1] = static_cast<uint8_t>(v >> 8);
}
void PutU32(CanFrame* f, int at, uint32_t v) {
  for (int i = 0; i < 4; ++i) f->data[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
uint16_t GetU16(const CanFrame& f, int at) {
  return static_cast<uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}
uint32_t GetU32(const CanFrame& f, int at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | f.data[at + i];
  return v;
}

CanFrame MakeFrame(uint32_t id, uint8_t dlc) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

std::string Hex(uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

std::string Object(uint16_t index, uint8_t sub) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", index, sub);
  return buf;
}

Status NullFrame(const char* what) {
  return Status(StatusCode::kNullArgument, std::string("canopen: ") + what + ": null output");
}

Status CheckNode(uint8_t node, bool allow_broadcast, const char* what) {
  if ((node == 0 && !allow_broadcast) || node > kMaxNodeId) {
    return Status(StatusCode::kInvalidArgument, std::string("canopen: ") + what + ": node id " +
                                                    std::to_string(node) + " outside 1..127");
  }
  return Status::Ok();
}

// Shared id-range/format/DLC check for the decoders; node-addressed ranges are base+1..base+127.
Status CheckFrame(const CanFrame& f, uint32_t first_id, uint32_t last_id, uint8_t dlc,
                  const char* what) {
  if (f.extended || f.remote || f.id < first_id || f.id > last_id) {
    return Status(StatusCode::kInvalidArgument,
                  std::string("canopen: expected ") + what + " (" + Hex(first_id, 3) +
                      (last_id != first_id ? "-" + Hex(last_id, 3) : std::string()) +
                      ", standard data frame), got " + ToString(f));
  }
  if (f.dlc != dlc) {
    return Status(StatusCode::kSizeMismatch, std::string("canopen: ") + what + " needs DLC " +
                                                 std::to_string(dlc) + ", got " + ToString(f));
  }
  return Status::Ok();
}

uint32_t SizeMask(uint8_t size) {
  return size == 0 || size >= 4 ? 0xFFFFFFFFu : ((1u << (8 * size)) - 1u);
}

Status EncodePair(uint32_t id, uint8_t node, const ChannelPair& p, CanFrame* frame,
                  const char* what) {
  if (frame == nullptr) return NullFrame(what);
  INTENTNAV_RETURN_IF_ERROR(CheckNode(node, false, what));
  CanFrame f = MakeFrame(id, 8);
  PutU32(&f, 0, static_cast<uint32_t>(p.ch1));
  PutU32(&f, 4, static_cast<uint32_t>(p.ch2));
  *frame = f;
  return Status::Ok();
}

Status DecodePair(const CanFrame& f, uint32_t base, uint8_t* node, ChannelPair* p,
                  const char* what) {
  if (node == nullptr || p == nullptr) return NullFrame(what);
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, base + 1, base + kMaxNodeId, 8, what));
  *node = static_cast<uint8_t>(f.id - base);
  p->ch1 = static_cast<int32_t>(GetU32(f, 0));
  p->ch2 = static_cast<int32_t>(GetU32(f, 4));
  return Status::Ok();
}

}  // namespace

const char* NmtCommandName(NmtCommand c) {
  switch (c) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown";
}

const char* NmtStateName(NmtState s) {
  switch (s) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown";
}

Status EncodeNmt(NmtCommand command, uint8_t node, CanFrame* frame) {
  if (frame == nullptr) return NullFrame("NMT");
  INTENTNAV_RETURN_IF_ERROR(CheckNode(node, true, "NMT"));
  CanFrame f = MakeFrame(kNmtId, 2);
  f.data[0] = static_cast<uint8_t>(command);
  f.data[1] = node;
  *frame = f;
  return Status::Ok();
}

Status DecodeNmt(const CanFrame& f, NmtCommand* command, uint8_t* node) {
  if (command == nullptr || node == nullptr) return NullFrame("NMT");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, kNmtId, kNmtId, 2, "NMT"));
  const uint8_t c = f.data[0];
  if (c != 0x01 && c != 0x02 && c != 0x80 && c != 0x81 && c != 0x82) {
    return Status(StatusCode::kInvalidArgument,
                  "canopen: NMT unknown command " + Hex(c, 2) + " in " + ToString(f));
  }
  if (f.data[1] > kMaxNodeId) {
    return Status(StatusCode::kInvalidArgument,
                  "canopen: NMT node id " + std::to_string(f.data[1]) + " > 127 in " + ToString(f));
  }
  *command = static_cast<NmtCommand>(c);
  *node = f.data[1];
  return Status::Ok();
}

Status EncodeHeartbeat(uint8_t node, NmtState state, CanFrame* frame) {
  if (frame == nullptr) return NullFrame("heartbeat");
  INTENTNAV_RETURN_IF_ERROR(CheckNode(node, false, "heartbeat"));
  CanFrame f = MakeFrame(kHeartbeatBase + node, 1);
  f.data[0] = static_cast<uint8_t>(state);
  *frame = f;
  return Status::Ok();
}

Status DecodeHeartbeat(const CanFrame& f, uint8_t* node, NmtState* state) {
  if (node == nullptr || state == nullptr) return NullFrame("heartbeat");
  INTENTNAV_RETURN_IF_ERROR(
      CheckFrame(f, kHeartbeatBase + 1, kHeartbeatBase + kMaxNodeId, 1, "heartbeat"));
  // Bit 7 is the node-guarding toggle bit; heartbeats send it as 0, tolerate it anyway.
  const uint8_t s = f.data[0] & 0x7F;
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) {
    return Status(StatusCode::kInvalidArgument, "canopen: heartbeat unknown NMT state " +
                                                    Hex(f.data[0], 2) + " in " + ToString(f));
  }
  *node = static_cast<uint8_t>(f.id - kHeartbeatBase);
  *state = static_cast<NmtState>(s);
  return Status::Ok();
}

CanFrame EncodeSync() { return MakeFrame(kSyncId, 0); }

bool IsSync(const CanFrame& f) { return !f.extended && !f.remote && f.id == kSyncId; }

Status EncodeEmergency(uint8_t node, const Emergency& e, CanFrame* frame) {
  if (frame == nullptr) return NullFrame("EMCY");
  INTENTNAV_RETURN_IF_ERROR(CheckNode(node, false, "EMCY"));
  CanFrame f = MakeFrame(kEmcyBase + node, 8);
  PutU16(&f, 0, e.error_code);
  f.data[2] = e.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  *frame = f;
  return Status::Ok();
}

Status DecodeEmergency(const CanFrame& f, uint8_t* node, Emergency* e) {
  if (node == nullptr || e == nullptr) return NullFrame("EMCY");
  INTENTNAV_RETURN_IF_ERROR(CheckFrame(f, kEmcyBase + 1, kEmcyBase + kMaxNodeId, 8, "EMCY"));
  *node = static_cast<uint8_t>(f.id - kEmcyBase);
  e->error_code = GetU16(f, 0);
  e->error_register = f.data[2];
  for (int i = 0; i < 5; ++i) e->vendor[i] = f.data[3 + i];
  return Status::Ok();
}

SdoMessage SdoWrite(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size) {
  return SdoMessage{SdoCommand::kDownloadRequest, index, subindex, value, size};
}
SdoMessage SdoRead(uint16_t index, uint8_t subindex) {
  return SdoMessage{SdoCommand::kUploadRequest, index, subindex, 0, 0};
}
SdoMessage SdoWriteAck(uint16_t index, uint8_t subindex) {
  return SdoMessage{SdoCommand::kDownloadAck, index, subindex, 0, 0};
}
SdoMessage SdoReadReply(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size) {
  return SdoMessage{SdoCommand::kUploadReply, index, subindex, value, size};
}
SdoMessage SdoAbortMessage(uint16_t index, uint8_t subindex, uint32_t abort_code) {
  return SdoMessage{SdoCommand::kAbort, index, subindex, abort_code, 4};
}

Status EncodeSdo(SdoDirection direction, uint8_t node, const SdoMessage& m, CanFrame* frame) {
  if (frame == nullptr) return NullFrame("SDO");
  INTENTNAV_RETURN_IF_ERROR(CheckNode(node, false, "SDO"));
  const bool request = direction == SdoDirection::kRequest;
  const std::string what = "canopen: SDO " + Object(m.index, m.subindex) + ": ";
  auto bad = [&](const std::string& why) {
    return Status(StatusCode::kInvalidArgument, what + why);
  };
  uint8_t specifier = 0;
  uint32_t data = 0;
  switch (m.command) {
    case SdoCommand::kDownloadRequest:
    case SdoCommand::kUploadReply: {
      if ((m.command == SdoCommand::kDownloadRequest) != request) {
        return bad("command does not belong to this direction");
      }
      if (m.size > 4) return bad("expedited size " + std::to_string(m.size) + " outside 1..4");
      if ((m.value & ~SizeMask(m.size)) != 0) {
        return bad("value " + Hex(m.value, 8) + " wider than " + std::to_string(m.size) +
                   " byte(s)");
      }
      const uint8_t base = request ? 0x20 : 0x40;
      // e = 1, s = 1, n = unused bytes; size 0 -> e = 1, s = 0 (size not indicated).
      specifier = m.size == 0 ? static_cast<uint8_t>(base | 0x02)
                              : static_cast<uint8_t>(base | ((4 - m.size) << 2) | 0x03);
      data = m.value;
      break;
    }
    case SdoCommand::kDownloadAck:
      if (request) return bad("download ack is a server reply");
      specifier = 0x60;
      break;
    case SdoCommand::kUploadRequest:
      if (!request) return bad("upload request is a client request");
      specifier = 0x40;
      break;
    case SdoCommand::kAbort:
      specifier = 0x80;
      data = m.value;
      break;
  }
  CanFrame f = MakeFrame((request ? kSdoRxBase : kSdoTxBase) + node, 8);
  f.data[0] = specifier;
  PutU16(&f, 1, m.index);
  f.data[3] = m.subindex;
  PutU32(&f, 4, data);
  *frame = f;
  return Status::Ok();
}

Status DecodeSdo(const CanFrame& f, SdoDirection* direction, uint8_t* node, SdoMessage* m) {
  if (direction == nullptr || node == nullptr || m == nullptr) return NullFrame("SDO");
  SdoDirection dir;
  if (!f.extended && !f.remote && f.id > kSdoTxBase && f.id <= kSdoTxBase + kMaxNodeId) {
    dir = SdoDirection::kReply;
  } else if (!f.extended && !f.remote && f.id > kSdoRxBase && f.id <= kSdoRxBase + kMaxNodeId) {
    dir = SdoDirection::kRequest;
  } else {
    return Status(StatusCode::kInvalidArgument,
                  "canopen: expected SDO (0x581-0x5FF or 0x601-0x67F, standard data frame), "
                  "got " +
                      ToString(f));
  }
  if (f.dlc != 8) {
    return Status(StatusCode::kSizeMismatch, "canopen: SDO needs DLC 8, got " + ToString(f));
  }
  const bool request = dir == SdoDirection::kRequest;
  const uint8_t s = f.data[0];
  SdoMessage out;
  out.index = GetU16(f, 1);
  out.subindex = f.data[3];
  const uint32_t data = GetU32(f, 4);
  auto sized = [&](SdoCommand c) {
    out.command = c;
    out.size = (s & 0x01) ? static_cast<uint8_t>(4 - ((s >> 2) & 0x03)) : 0;
    out.value = data & SizeMask(out.size);
  };
  if (s == 0x80) {
    out.command = SdoCommand::kAbort;
    out.value = data;
    out.size = 4;
  } else if (request && (s == 0x2F || s == 0x2B || s == 0x27 || s == 0x23 || s == 0x22)) {
    sized(SdoCommand::kDownloadRequest);
  } else if (request && s == 0x40) {
    out.command = SdoCommand::kUploadRequest;
  } else if (!request && s == 0x60) {
    out.command = SdoCommand::kDownloadAck;
  } else if (!request && (s == 0x4F || s == 0x4B || s == 0x47 || s == 0x43 || s == 0x42)) {
    sized(SdoCommand::kUploadReply);
  } else {
    return Status(StatusCode::kInvalidArgument,
                  std::string("canopen: unknown SDO command specifier ") + Hex(s, 2) + " in " +
                      (request ? "request " : "reply ") + ToString(f) +
                      " (only expedited transfers are supported)");
  }
  *direction = dir;
  *node = static_cast<uint8_t>(f.id - (request ? kSdoRxBase : kSdoTxBase));
  *m = out;
  return Status::Ok();
}

const char* SdoAbortName(uint32_t code) {
  switch (code) {
    case 0x05030000:
      return "toggle bit not alternated";
    case 0x05040000:
      return "SDO protocol timed out";
    case 0x05040001:
      return "client/server command specifier not valid or unknown";
    case 0x05040002:
      return "invalid block size";
    case 0x05040003:
      return "invalid sequence number";
    case 0x05040004:
      return "CRC error";
    case 0x05040005:
      return "out of memory";
    case 0x06010000:
      return "unsupported access to an object";
    case 0x06010001:
      return "attempt to read a write only object";
    case 0x06010002:
      return "attempt to write a read only object";
    case 0x06020000:
      return "object does not exist in the object dictionary";
    case 0x06040041:
      return "object cannot be mapped to the PDO";
    case 0x06040042:
      return "number and length of objects to be mapped would exceed PDO length";
    case 0x06040043:
      return "general parameter incompatibility";
    case 0x06040047:
      return "general internal incompatibility in the device";
    case 0x06060000:
      return "access failed due to a hardware error";
    case 0x06070010:
      return "data type does not match, length of service parameter does not match";
    case 0x06070012:
      return "data type does not match, length of service parameter too high";
    case 0x06070013:
      return "data type does not match, length of service parameter too low";
    case 0x06090011:
      return "sub-index does not exist";
    case 0x06090030:
      return "invalid value for parameter";
    case 0x06090031:
      return "value of parameter written too high";
    case 0x06090032:
      return "value of parameter written too low";
    case 0x06090036:
      return "maximum value is less than minimum value";
    case 0x060A0023:
      return "resource not available: SDO connection";
    case 0x08000000:
      return "general error";
    case 0x08000020:
      return "data cannot be transferred or stored to the application";
    case 0x08000021:
      return "data cannot be transferred or stored to the application because of local control";
    case 0x08000022:
      return "data cannot be transferred or stored to the application because of the present "
             "device state";
    case 0x08000023:
      return "object dictionary dynamic generation fails or no object dictionary";
    case 0x08000024:
      return "no data available";
  }
  return "unknown abort code";
}

std::string DescribeAbort(uint32_t code) { return Hex(code, 8) + " (" + SdoAbortName(code) + ")"; }

Status EncodeTargetVelocity(uint8_t node, const ChannelPair& rpm, CanFrame* frame) {
  const uint32_t id = node >= 1 && node <= kMaxNodeId ? RpdoId(1, node) : 0;
  return EncodePair(id, node, rpm, frame, "RPDO1 target velocity");
}
Status DecodeTargetVelocity(const CanFrame& f, uint8_t* node, ChannelPair* rpm) {
  return DecodePair(f, RpdoId(1, 0), node, rpm, "RPDO1 target velocity");
}
Status EncodeActualVelocity(uint8_t node, const ChannelPair& raw, CanFrame* frame) {
  const uint32_t id = node >= 1 && node <= kMaxNodeId ? TpdoId(1, node) : 0;
  return EncodePair(id, node, raw, frame, "TPDO1 actual velocity");
}
Status DecodeActualVelocity(const CanFrame& f, uint8_t* node, ChannelPair* raw) {
  return DecodePair(f, TpdoId(1, 0), node, raw, "TPDO1 actual velocity");
}

const char* Cia402StateName(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return "NotReadyToSwitchOn";
    case Cia402State::kSwitchOnDisabled:
      return "SwitchOnDisabled";
    case Cia402State::kReadyToSwitchOn:
      return "ReadyToSwitchOn";
    case Cia402State::kSwitchedOn:
      return "SwitchedOn";
    case Cia402State::kOperationEnabled:
      return "OperationEnabled";
    case Cia402State::kQuickStopActive:
      return "QuickStopActive";
    case Cia402State::kFaultReactionActive:
      return "FaultReactionActive";
    case Cia402State::kFault:
      return "Fault";
    case Cia402State::kUnknown:
      return "Unknown";
  }
  return "Unknown";
}

Cia402State DecodeStatusword(uint16_t sw) {
  switch (sw & 0x4F) {
    case 0x00:
      return Cia402State::kNotReadyToSwitchOn;
    case 0x40:
      return Cia402State::kSwitchOnDisabled;
    case 0x0F:
      return Cia402State::kFaultReactionActive;
    case 0x08:
      return Cia402State::kFault;
    default:
      break;
  }
  switch (sw & 0x6F) {
    case 0x21:
      return Cia402State::kReadyToSwitchOn;
    case 0x23:
      return Cia402State::kSwitchedOn;
    case 0x27:
      return Cia402State::kOperationEnabled;
    case 0x07:
      return Cia402State::kQuickStopActive;
    default:
      break;
  }
  return Cia402State::kUnknown;
}

uint16_t StatusBits(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return 0x00;
    case Cia402State::kSwitchOnDisabled:
      return 0x40;
    case Cia402State::kReadyToSwitchOn:
      return 0x21;
    case Cia402State::kSwitchedOn:
      return 0x23;
    case Cia402State::kOperationEnabled:
      return 0x27;
    case Cia402State::kQuickStopActive:
      return 0x07;
    case Cia402State::kFaultReactionActive:
      return 0x0F;
    case Cia402State::kFault:
      return 0x08;
    case Cia402State::kUnknown:
      return 0x00;
  }
  return 0x00;
}

Cia402State NextState(Cia402State s, uint16_t cw, uint16_t previous) {
  using S = Cia402State;
  if (cw & controlword::kFaultReset) {
    // Only the rising edge resets, and only a latched fault (transition 15).
    const bool edge = (previous & controlword::kFaultReset) == 0;
    return s == S::kFault && edge ? S::kSwitchOnDisabled : s;
  }
  if (s == S::kFault || s == S::kFaultReactionActive || s == S::kNotReadyToSwitchOn ||
      s == S::kUnknown) {
    return s;  // the controlword cannot leave these except by fault reset
  }
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x07) == 0x06;
  const bool switch_on = (cw & 0x0F) == 0x07;
  const bool enable = (cw & 0x0F) == 0x0F;
  switch (s) {
    case S::kSwitchOnDisabled:
      return shutdown ? S::kReadyToSwitchOn : s;  // 2
    case S::kReadyToSwitchOn:
      if (disable_voltage || quick_stop) return S::kSwitchOnDisabled;  // 7
      if (switch_on) return S::kSwitchedOn;                            // 3
      if (enable) return S::kOperationEnabled;                         // 3 + 4
      return s;
    case S::kSwitchedOn:
      if (disable_voltage || quick_stop) return S::kSwitchOnDisabled;  // 10
      if (shutdown) return S::kReadyToSwitchOn;                        // 6
      if (enable) return S::kOperationEnabled;                         // 4
      return s;
    case S::kOperationEnabled:
      if (disable_voltage) return S::kSwitchOnDisabled;  // 9
      if (quick_stop) return S::kQuickStopActive;        // 11
      if (shutdown) return S::kReadyToSwitchOn;          // 8
      if (switch_on) return S::kSwitchedOn;              // 5
      return s;
    case S::kQuickStopActive:
      if (disable_voltage) return S::kSwitchOnDisabled;  // 12
      if (enable) return S::kOperationEnabled;           // 16
      return s;
    default:
      return s;
  }
}

}  // namespace intentnav::can::canopen
