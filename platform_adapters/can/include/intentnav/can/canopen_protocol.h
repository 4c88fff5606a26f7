// CANopen (CiA 301) and the CiA 402 drive profile, as far as a velocity-mode wheel drive
// needs them: pure encode/decode of NMT, heartbeat, SYNC, EMCY, expedited SDO and the
// velocity PDOs, plus the 402 statusword/controlword state machine. No I/O, so the host
// driver, the SDO client and the simulated drive share one definition of the wire format.
// Multi-byte fields are little-endian (CANopen), unlike AgileX.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "intentnav/can/can_frame.h"
#include "intentnav/core/status.h"

namespace intentnav::can::canopen {

// --- Identifiers (standard 11-bit, pre-defined connection set).
constexpr uint32_t kNmtId = 0x000;
constexpr uint32_t kSyncId = 0x080;
constexpr uint32_t kEmcyBase = 0x080;       // + node
constexpr uint32_t kSdoTxBase = 0x580;      // server -> client (reply), + node
constexpr uint32_t kSdoRxBase = 0x600;      // client -> server (request), + node
constexpr uint32_t kHeartbeatBase = 0x700;  // + node
constexpr uint8_t kMaxNodeId = 127;

// TPDO n (1..4): 0x180/0x280/0x380/0x480 + node; RPDO n: 0x200/0x300/0x400/0x500 + node.
// Preconditions (not checked): 1 <= n <= 4, 1 <= node <= 127.
constexpr uint32_t TpdoId(int n, uint8_t node) { return 0x080u + 0x100u * n + node; }
constexpr uint32_t RpdoId(int n, uint8_t node) { return 0x100u + 0x100u * n + node; }

// --- Object dictionary indices used by the drive profile.
constexpr uint16_t kDeviceType = 0x1000;
constexpr uint16_t kHeartbeatProducerTime = 0x1017;  // u16 ms, 0 = off
constexpr uint16_t kRpdo1Communication = 0x1400;     // sub 1 COB-ID (bit 31 = PDO disabled)
constexpr uint16_t kRpdo1Mapping = 0x1600;           // sub 0 count, sub 1.. u32 entries
constexpr uint16_t kTpdo1Communication = 0x1800;     // sub 1 COB-ID, 2 type, 5 event timer
constexpr uint16_t kTpdo1Mapping = 0x1A00;
constexpr uint16_t kCommLossProtection = 0x2000;  // ZLAC-specific u16 ms, 0 = off
constexpr uint16_t kErrorCode = 0x603F;           // u16, last fault
constexpr uint16_t kControlword = 0x6040;         // u16
constexpr uint16_t kStatusword = 0x6041;          // u16
constexpr uint16_t kModesOfOperation = 0x6060;    // i8
constexpr uint16_t kModesOfOperationDisplay = 0x6061;
constexpr uint16_t kVelocityActual = 0x606C;    // i32, sub 1/2 per channel on dual drives
constexpr uint16_t kAccelerationTime = 0x6083;  // ms (ZLAC: sub 1/2 per channel)
constexpr uint16_t kDecelerationTime = 0x6084;
constexpr uint16_t kTargetVelocity = 0x60FF;  // i32 rpm, sub 1/2 per channel on dual drives
constexpr int8_t kModeProfileVelocity = 3;

// A mapping entry (0x1600/0x1A00 sub n): index << 16 | sub << 8 | bit length.
constexpr uint32_t PdoMapEntry(uint16_t index, uint8_t sub, uint8_t bits) {
  return (static_cast<uint32_t>(index) << 16) | (static_cast<uint32_t>(sub) << 8) | bits;
}

// --- NMT
enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
const char* NmtCommandName(NmtCommand command);
const char* NmtStateName(NmtState state);

// node 0 addresses every node; > 127 -> kInvalidArgument, frame untouched.
Status EncodeNmt(NmtCommand command, uint8_t node, CanFrame* frame);
Status DecodeNmt(const CanFrame& frame, NmtCommand* command, uint8_t* node);

// Heartbeat / boot-up (state kBootUp): 0x700 + node, 1 byte.
Status EncodeHeartbeat(uint8_t node, NmtState state, CanFrame* frame);
Status DecodeHeartbeat(const CanFrame& frame, uint8_t* node, NmtState* state);

CanFrame EncodeSync();  // 0x080, DLC 0 (no counter)
bool IsSync(const CanFrame& frame);

// --- EMCY: 0x080 + node, [error code u16, error register u8, 5 vendor bytes].
// Error code 0x0000 means "error reset / no error" (sent when a fault clears).
struct Emergency {
  uint16_t error_code = 0;
  uint8_t error_register = 0;
  std::array<uint8_t, 5> vendor{};
};
Status EncodeEmergency(uint8_t node, const Emergency& emcy, CanFrame* frame);
Status DecodeEmergency(const CanFrame& frame, uint8_t* node, Emergency* emcy);

// --- Expedited SDO. Segmented and block transfers are out of scope: their specifiers
// decode as kInvalidArgument ("unknown SDO command specifier").
enum class SdoCommand : int {
  kDownloadRequest = 0,  // client write, 0x2F/0x2B/0x27/0x23 (0x22: size not indicated)
  kDownloadAck = 1,      // server 0x60
  kUploadRequest = 2,    // client read, 0x40
  kUploadReply = 3,      // server 0x4F/0x4B/0x47/0x43 (0x42: size not indicated)
  kAbort = 4,            // either direction 0x80, abort code in bytes 4-7
};
enum class SdoDirection : int {
  kRequest = 0,  // client -> server, 0x600 + node
  kReply = 1,    // server -> client, 0x580 + node
};
struct SdoMessage {
  SdoCommand command = SdoCommand::kUploadRequest;
  uint16_t index = 0;
  uint8_t subindex = 0;
  uint32_t value = 0;  // data (download request / upload reply) or abort code (abort)
  uint8_t size = 0;    // data bytes 1..4; 0 = not indicated (0x22/0x42, treat as 4)
};
SdoMessage SdoWrite(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size);
SdoMessage SdoRead(uint16_t index, uint8_t subindex);
SdoMessage SdoWriteAck(uint16_t index, uint8_t subindex);
SdoMessage SdoReadReply(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size);
SdoMessage SdoAbortMessage(uint16_t index, uint8_t subindex, uint32_t abort_code);

// kInvalidArgument for a node outside 1..127, a size outside 1..4 (0 allowed for replies:
// encodes 0x42), a command that does not belong to `direction`, or data wider than size.
Status EncodeSdo(SdoDirection direction, uint8_t node, const SdoMessage& message, CanFrame* frame);
// Decodes 0x581-0x5FF (reply) or 0x601-0x67F (request). kInvalidArgument for another id,
// remote/extended frames, an unknown specifier or one not valid for that direction;
// kSizeMismatch for DLC != 8. Data beyond `size` is masked off.
Status DecodeSdo(const CanFrame& frame, SdoDirection* direction, uint8_t* node,
                 SdoMessage* message);

// CiA 301 abort codes used by the drives and the simulator.
constexpr uint32_t kAbortToggleBit = 0x05030000;
constexpr uint32_t kAbortTimeout = 0x05040000;
constexpr uint32_t kAbortUnknownCommand = 0x05040001;
constexpr uint32_t kAbortUnsupportedAccess = 0x06010000;
constexpr uint32_t kAbortWriteOnly = 0x06010001;
constexpr uint32_t kAbortReadOnly = 0x06010002;
constexpr uint32_t kAbortNoObject = 0x06020000;
constexpr uint32_t kAbortLengthMismatch = 0x06070010;
constexpr uint32_t kAbortNoSubindex = 0x06090011;
constexpr uint32_t kAbortValueRange = 0x06090030;
constexpr uint32_t kAbortGeneral = 0x08000000;
constexpr uint32_t kAbortDeviceState = 0x08000022;
// "object does not exist in the object dictionary"; "unknown abort code" when not in the
// CiA 301 table.
const char* SdoAbortName(uint32_t abort_code);
// "0x06020000 (object does not exist in the object dictionary)" for messages.
std::string DescribeAbort(uint32_t abort_code);

// --- Velocity PDOs of a dual-channel drive: two int32 little-endian values, channel 1
// (sub-index 1) in bytes 0-3 and channel 2 in bytes 4-7. RPDO1 carries 0x60FF (rpm),
// TPDO1 carries 0x606C (drive units; ZLAC: 0.1 rpm, the host scales).
struct ChannelPair {
  int32_t ch1 = 0;
  int32_t ch2 = 0;
};
Status EncodeTargetVelocity(uint8_t node, const ChannelPair& rpm, CanFrame* frame);  // RPDO1
Status DecodeTargetVelocity(const CanFrame& frame, uint8_t* node, ChannelPair* rpm);
Status EncodeActualVelocity(uint8_t node, const ChannelPair& raw, CanFrame* frame);  // TPDO1
Status DecodeActualVelocity(const CanFrame& frame, uint8_t* node, ChannelPair* raw);

// --- CiA 402 device control.
namespace controlword {
constexpr uint16_t kDisableVoltage = 0x00;
constexpr uint16_t kQuickStop = 0x02;
constexpr uint16_t kShutdown = 0x06;
constexpr uint16_t kSwitchOn = 0x07;  // also "disable operation" from OperationEnabled
constexpr uint16_t kEnableOperation = 0x0F;
constexpr uint16_t kFaultReset = 0x80;  // acts on the rising edge of bit 7
}  // namespace controlword

enum class Cia402State : int {
  kNotReadyToSwitchOn = 0,
  kSwitchOnDisabled = 1,
  kReadyToSwitchOn = 2,
  kSwitchedOn = 3,
  kOperationEnabled = 4,
  kQuickStopActive = 5,
  kFaultReactionActive = 6,
  kFault = 7,
  kUnknown = 8,  // a bit pattern the profile does not define
};
const char* Cia402StateName(Cia402State state);

// Statusword bits beyond the state pattern.
constexpr uint16_t kStatusVoltageEnabled = 0x0010;
constexpr uint16_t kStatusWarning = 0x0080;
constexpr uint16_t kStatusRemote = 0x0200;
constexpr uint16_t kStatusTargetReached = 0x0400;

// Standard masks: 0x4F for NotReady/SwitchOnDisabled/FaultReaction/Fault, 0x6F for the rest.
Cia402State DecodeStatusword(uint16_t statusword);
// The state bits of `state` (0 for kUnknown); callers OR in the extra bits above.
uint16_t StatusBits(Cia402State state);

// The profile's state machine: the state after the drive receives `controlword` in `state`
// (previous controlword needed for the fault-reset edge). Commands not valid in a state
// leave it unchanged; automatic transitions (NotReady -> SwitchOnDisabled, FaultReaction ->
// Fault) are the drive's business, not the controlword's.
Cia402State NextState(Cia402State state, uint16_t controlword, uint16_t previous_controlword);

}  // namespace intentnav::can::canopen
