// CANopen / CiA 402: every frame decoder, the statusword and state machine helpers, the
// SDO client's reply handling (replies, aborts, wrong objects, late duplicates, timeouts)
// and the mecanum driver's receive path, all from frames built from the fuzz bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "can_frames.h"
#include "fuzz_input.h"
#include "intentnav/can/canopen_protocol.h"
#include "intentnav/can/cia402_mecanum_driver.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/sdo_client.h"

namespace co = intentnav::can::canopen;
using intentnav::can::CanFrame;

namespace {

const std::vector<uint32_t>& Ids() {
  static const std::vector<uint32_t> ids = {co::kNmtId,
                                            co::kSyncId,
                                            co::kEmcyBase + 1,
                                            co::kEmcyBase + 2,
                                            co::kSdoTxBase + 1,
                                            co::kSdoTxBase + 2,
                                            co::kSdoTxBase + 1,
                                            co::kSdoTxBase + 2,
                                            co::kSdoRxBase + 1,
                                            co::kSdoRxBase + 127,
                                            co::kHeartbeatBase + 1,
                                            co::kHeartbeatBase + 2,
                                            co::TpdoId(1, 1),
                                            co::TpdoId(1, 2),
                                            co::RpdoId(1, 1),
                                            co::RpdoId(1, 2),
                                            co::kSdoTxBase,
                                            co::kSdoTxBase + 0x7F,
                                            0x5FF,
                                            co::kHeartbeatBase,
                                            0x77F};
  return ids;
}

void DecodeAll(const CanFrame& f) {
  co::NmtCommand cmd;
  co::NmtState state;
  uint8_t node = 0;
  if (co::DecodeNmt(f, &cmd, &node).ok()) (void)co::NmtCommandName(cmd);
  if (co::DecodeHeartbeat(f, &node, &state).ok()) (void)co::NmtStateName(state);
  (void)co::IsSync(f);
  co::Emergency emcy;
  (void)co::DecodeEmergency(f, &node, &emcy);
  co::SdoDirection dir;
  co::SdoMessage msg;
  if (co::DecodeSdo(f, &dir, &node, &msg).ok()) {
    if (msg.command == co::SdoCommand::kAbort) (void)co::DescribeAbort(msg.value);
    // A decoded message re-encodes, and to the same message.
    CanFrame g;
    if (co::EncodeSdo(dir, node, msg, &g).ok()) {
      co::SdoDirection dir2;
      uint8_t node2 = 0;
      co::SdoMessage msg2;
      if (!co::DecodeSdo(g, &dir2, &node2, &msg2).ok()) std::abort();
      if (dir2 != dir || node2 != node || msg2.command != msg.command || msg2.index != msg.index ||
          msg2.subindex != msg.subindex || msg2.value != msg.value) {
        std::abort();
      }
    }
  }
  co::ChannelPair pair;
  (void)co::DecodeTargetVelocity(f, &node, &pair);
  (void)co::DecodeActualVelocity(f, &node, &pair);
  const uint16_t sw = static_cast<uint16_t>(f.data[0] | (f.data[1] << 8));
  const co::Cia402State s = co::DecodeStatusword(sw);
  (void)co::Cia402StateName(s);
  (void)co::StatusBits(s);
  const uint16_t cw = static_cast<uint16_t>(f.data[2] | (f.data[3] << 8));
  (void)co::Cia402StateName(co::NextState(s, cw, sw));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;
  intentnav::fuzz::FuzzInput in(data, size);
  const uint8_t mode = in.U8();

  intentnav::can::LoopbackBus bus(64);
  std::unique_ptr<intentnav::can::FrameTransport> host = bus.Connect();
  std::unique_ptr<intentnav::can::FrameTransport> drives = bus.Connect();
  std::unique_ptr<intentnav::can::FrameTransport> sdo_end = bus.Connect();

  intentnav::can::SdoClientOptions sdo_opt;
  sdo_opt.retries = mode & 3;
  sdo_opt.max_queue = 8;
  intentnav::can::SdoClient sdo(sdo_end.get(), 1, sdo_opt);

  intentnav::can::Cia402MecanumOptions opt;
  opt.velocity_path = (mode & 4) != 0 ? intentnav::can::Cia402VelocityPath::kSdo
                                      : intentnav::can::Cia402VelocityPath::kRpdo;
  opt.configure_pdo_mapping = (mode & 8) != 0;
  intentnav::can::Cia402MecanumDriver driver(host.get(), opt);

  double now = 0.0;
  (void)driver.Enable(now);
  while (!in.empty()) {
    const uint8_t op = in.U8();
    switch (op % 4) {
      case 0:
        (void)sdo.Read(static_cast<uint16_t>(0x6000 | (op & 0xF0)), op & 3, op);
        break;
      case 1:
        (void)sdo.Write(co::kControlword, 0, in.U8(), static_cast<uint8_t>(in.U8() % 6), op);
        break;
      case 2:
        (void)sdo.WriteLatest(co::kTargetVelocity, 1, in.U16(), 4, op);
        break;
      default:
        break;
    }
    const CanFrame f = intentnav::fuzz::NextFrame(in, Ids());
    DecodeAll(f);
    intentnav::Status err;
    (void)sdo.HandleFrame(f, now, &err);
    if (intentnav::can::IsValid(f)) (void)drives->Send(f);
    now += (op >> 4) * 0.02;
    (void)sdo.Poll(now);
    intentnav::can::SdoResult r;
    while (sdo.PopResult(&r)) {
    }
    if ((op & 0x0C) == 0x0C) {
      intentnav::can::BodyTwist t{in.Double(0.5), in.Double(0.5), in.Double(1.0)};
      (void)driver.SendVelocity(t, now);
    }
    (void)driver.Poll(now);
    (void)driver.status();
    std::vector<CanFrame> sent;
    (void)drives->Receive(&sent);
    (void)sdo_end->Receive(&sent);
  }
  sdo.Cancel(now);
  (void)driver.Disable(now);
  return 0;
}
