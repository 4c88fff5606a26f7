// CANopen / CiA 402 wire format (byte-exact against CiA 301/402 as summarised in
// robot-interfaces.md) and the non-blocking SDO client.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "intentnav/can/canopen_protocol.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/sdo_client.h"

namespace intentnav::can {
namespace {

using namespace canopen;  // NOLINT: test brevity

CanFrame Frame(uint32_t id, std::vector<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size() && i < 8; ++i) f.data[i] = bytes[i];
  return f;
}

CanFrame Sdo(SdoDirection dir, uint8_t node, const SdoMessage& m) {
  CanFrame f;
  EXPECT_TRUE(EncodeSdo(dir, node, m, &f).ok());
  return f;
}

// ---- NMT / heartbeat / SYNC / EMCY / PDO ids

TEST(CanOpenProtocol, NmtFramesAreByteExact) {
  CanFrame f;
  ASSERT_TRUE(EncodeNmt(NmtCommand::kStart, 1, &f).ok());
  EXPECT_EQ(f, Frame(0x000, {0x01, 0x01}));
  ASSERT_TRUE(EncodeNmt(NmtCommand::kEnterPreOperational, 0, &f).ok());  // all nodes
  EXPECT_EQ(f, Frame(0x000, {0x80, 0x00}));
  ASSERT_TRUE(EncodeNmt(NmtCommand::kStop, 2, &f).ok());
  EXPECT_EQ(f, Frame(0x000, {0x02, 0x02}));
  ASSERT_TRUE(EncodeNmt(NmtCommand::kResetNode, 127, &f).ok());
  EXPECT_EQ(f, Frame(0x000, {0x81, 0x7F}));
  ASSERT_TRUE(EncodeNmt(NmtCommand::kResetCommunication, 3, &f).ok());
  EXPECT_EQ(f, Frame(0x000, {0x82, 0x03}));

  const CanFrame before = f;
  Status st = EncodeNmt(NmtCommand::kStart, 128, &f);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("128"), std::string::npos) << st.message();
  EXPECT_EQ(f, before);  // untouched

  NmtCommand c;
  uint8_t node = 0;
  ASSERT_TRUE(DecodeNmt(Frame(0x000, {0x80, 0x02}), &c, &node).ok());
  EXPECT_EQ(c, NmtCommand::kEnterPreOperational);
  EXPECT_EQ(node, 2);
  EXPECT_EQ(DecodeNmt(Frame(0x000, {0x01}), &c, &node).code(), StatusCode::kSizeMismatch);
  st = DecodeNmt(Frame(0x000, {0x03, 0x01}), &c, &node);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("0x03"), std::string::npos) << st.message();
  EXPECT_EQ(DecodeNmt(Frame(0x001, {0x01, 0x01}), &c, &node).code(), StatusCode::kInvalidArgument);
}

TEST(CanOpenProtocol, HeartbeatAndBootUp) {
  CanFrame f;
  ASSERT_TRUE(EncodeHeartbeat(2, NmtState::kOperational, &f).ok());
  EXPECT_EQ(f, Frame(0x702, {0x05}));
  ASSERT_TRUE(EncodeHeartbeat(1, NmtState::kBootUp, &f).ok());
  EXPECT_EQ(f, Frame(0x701, {0x00}));
  ASSERT_TRUE(EncodeHeartbeat(1, NmtState::kPreOperational, &f).ok());
  EXPECT_EQ(f, Frame(0x701, {0x7F}));
  ASSERT_TRUE(EncodeHeartbeat(1, NmtState::kStopped, &f).ok());
  EXPECT_EQ(f, Frame(0x701, {0x04}));

  uint8_t node = 0;
  NmtState s;
  ASSERT_TRUE(DecodeHeartbeat(Frame(0x77F, {0x7F}), &node, &s).ok());
  EXPECT_EQ(node, 127);
  EXPECT_EQ(s, NmtState::kPreOperational);
  EXPECT_EQ(DecodeHeartbeat(Frame(0x701, {0x05, 0x00}), &node, &s).code(),
            StatusCode::kSizeMismatch);
  EXPECT_EQ(DecodeHeartbeat(Frame(0x700, {0x05}), &node, &s).code(),
            StatusCode::kInvalidArgument);  // node 0 does not exist
  Status st = DecodeHeartbeat(Frame(0x701, {0x06}), &node, &s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("0x06"), std::string::npos) << st.message();
  EXPECT_STREQ(NmtStateName(NmtState::kPreOperational), "pre-operational");
}

TEST(CanOpenProtocol, SyncEmcyAndPdoIds) {
  EXPECT_EQ(EncodeSync(), Frame(0x080, {}));
  EXPECT_TRUE(IsSync(Frame(0x080, {})));
  EXPECT_FALSE(IsSync(Frame(0x081, {})));

  Emergency e;
  e.error_code = 0x2310;  // continuous over-current
  e.error_register = 0x03;
  e.vendor = {0xAA, 0, 0, 0, 0x55};
  CanFrame f;
  ASSERT_TRUE(EncodeEmergency(1, e, &f).ok());
  EXPECT_EQ(f, Frame(0x081, {0x10, 0x23, 0x03, 0xAA, 0, 0, 0, 0x55}));
  uint8_t node = 0;
  Emergency d;
  ASSERT_TRUE(DecodeEmergency(Frame(0x082, {0x30, 0x81, 0x01, 0, 0, 0, 0, 0}), &node, &d).ok());
  EXPECT_EQ(node, 2);
  EXPECT_EQ(d.error_code, 0x8130);
  EXPECT_EQ(d.error_register, 0x01);
  // 0x080 is SYNC, not an EMCY; a short EMCY is malformed.
  EXPECT_EQ(DecodeEmergency(Frame(0x080, {}), &node, &d).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeEmergency(Frame(0x081, {0x10, 0x23}), &node, &d).code(),
            StatusCode::kSizeMismatch);

  EXPECT_EQ(TpdoId(1, 1), 0x181u);
  EXPECT_EQ(TpdoId(2, 1), 0x281u);
  EXPECT_EQ(TpdoId(4, 2), 0x482u);
  EXPECT_EQ(RpdoId(1, 1), 0x201u);
  EXPECT_EQ(RpdoId(3, 5), 0x405u);
  EXPECT_EQ(RpdoId(4, 127), 0x57Fu);
  EXPECT_EQ(PdoMapEntry(0x60FF, 1, 32), 0x60FF0120u);
}

TEST(CanOpenProtocol, VelocityPdosAreLittleEndianChannelPairs) {
  CanFrame f;
  ASSERT_TRUE(EncodeTargetVelocity(1, ChannelPair{100, -100}, &f).ok());
  EXPECT_EQ(f, Frame(0x201, {0x64, 0, 0, 0, 0x9C, 0xFF, 0xFF, 0xFF}));
  ASSERT_TRUE(EncodeTargetVelocity(2, ChannelPair{0x01020304, 1000}, &f).ok());
  EXPECT_EQ(f, Frame(0x202, {0x04, 0x03, 0x02, 0x01, 0xE8, 0x03, 0, 0}));
  ASSERT_TRUE(EncodeActualVelocity(2, ChannelPair{-5, 12345}, &f).ok());
  EXPECT_EQ(f, Frame(0x182, {0xFB, 0xFF, 0xFF, 0xFF, 0x39, 0x30, 0, 0}));

  uint8_t node = 0;
  ChannelPair p;
  ASSERT_TRUE(
      DecodeActualVelocity(Frame(0x181, {0x10, 0x27, 0, 0, 0xF0, 0xD8, 0xFF, 0xFF}), &node, &p)
          .ok());
  EXPECT_EQ(node, 1);
  EXPECT_EQ(p.ch1, 10000);
  EXPECT_EQ(p.ch2, -10000);
  ASSERT_TRUE(
      DecodeTargetVelocity(Frame(0x201, {0x64, 0, 0, 0, 0x9C, 0xFF, 0xFF, 0xFF}), &node, &p).ok());
  EXPECT_EQ(p.ch1, 100);
  EXPECT_EQ(p.ch2, -100);

  Status st = DecodeActualVelocity(Frame(0x181, {1, 2, 3, 4}), &node, &p);
  EXPECT_EQ(st.code(), StatusCode::kSizeMismatch);
  EXPECT_NE(st.message().find("0x181 [4]"), std::string::npos) << st.message();
  EXPECT_EQ(DecodeActualVelocity(Frame(0x201, {0, 0, 0, 0, 0, 0, 0, 0}), &node, &p).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeTargetVelocity(0, ChannelPair{}, &f).code(), StatusCode::kInvalidArgument);
}

// ---- SDO

TEST(CanOpenProtocol, SdoDownloadSpecifiersBySize) {
  const auto req = SdoDirection::kRequest;
  EXPECT_EQ(Sdo(req, 1, SdoWrite(0x6060, 0, 3, 1)),
            Frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x03, 0, 0, 0}));
  EXPECT_EQ(Sdo(req, 1, SdoWrite(0x6040, 0, 0x000F, 2)),
            Frame(0x601, {0x2B, 0x40, 0x60, 0x00, 0x0F, 0x00, 0, 0}));
  EXPECT_EQ(Sdo(req, 2, SdoWrite(0x2000, 0, 0x030201, 3)),
            Frame(0x602, {0x27, 0x00, 0x20, 0x00, 0x01, 0x02, 0x03, 0}));
  EXPECT_EQ(Sdo(req, 1, SdoWrite(0x60FF, 1, static_cast<uint32_t>(-100), 4)),
            Frame(0x601, {0x23, 0xFF, 0x60, 0x01, 0x9C, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(Sdo(req, 1, SdoRead(0x6041, 0)), Frame(0x601, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(Sdo(SdoDirection::kReply, 1, SdoWriteAck(0x6040, 0)),
            Frame(0x581, {0x60, 0x40, 0x60, 0x00, 0, 0, 0, 0}));
}

TEST(CanOpenProtocol, SdoUploadRepliesAndAbort) {
  const auto rep = SdoDirection::kReply;
  EXPECT_EQ(Sdo(rep, 1, SdoReadReply(0x6041, 0, 0x0237, 2)),
            Frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}));
  EXPECT_EQ(Sdo(rep, 1, SdoReadReply(0x6061, 0, 3, 1)),
            Frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x03, 0, 0, 0}));
  EXPECT_EQ(Sdo(rep, 1, SdoReadReply(0x1234, 5, 0xABCDEF, 3)),
            Frame(0x581, {0x47, 0x34, 0x12, 0x05, 0xEF, 0xCD, 0xAB, 0}));
  EXPECT_EQ(Sdo(rep, 1, SdoReadReply(0x1000, 0, 0x00020192, 4)),
            Frame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_EQ(Sdo(rep, 3, SdoAbortMessage(0x2000, 0, kAbortNoObject)),
            Frame(0x583, {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));

  SdoDirection dir;
  uint8_t node = 0;
  SdoMessage m;
  ASSERT_TRUE(
      DecodeSdo(Frame(0x582, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0xEE, 0xEE}), &dir, &node, &m)
          .ok());
  EXPECT_EQ(dir, SdoDirection::kReply);
  EXPECT_EQ(node, 2);
  EXPECT_EQ(m.command, SdoCommand::kUploadReply);
  EXPECT_EQ(m.index, 0x6041);
  EXPECT_EQ(m.size, 2);
  EXPECT_EQ(m.value, 0x0237u);  // bytes beyond the size are masked off
  // 0x42: expedited, size not indicated -> all four bytes.
  ASSERT_TRUE(
      DecodeSdo(Frame(0x581, {0x42, 0x6C, 0x60, 0x01, 0x10, 0x27, 0, 0}), &dir, &node, &m).ok());
  EXPECT_EQ(m.command, SdoCommand::kUploadReply);
  EXPECT_EQ(m.size, 0);
  EXPECT_EQ(m.value, 10000u);
  ASSERT_TRUE(
      DecodeSdo(Frame(0x581, {0x80, 0x83, 0x60, 0x03, 0x11, 0x00, 0x09, 0x06}), &dir, &node, &m)
          .ok());
  EXPECT_EQ(m.command, SdoCommand::kAbort);
  EXPECT_EQ(m.subindex, 3);
  EXPECT_EQ(m.value, kAbortNoSubindex);
  ASSERT_TRUE(
      DecodeSdo(Frame(0x601, {0x2B, 0x40, 0x60, 0x00, 0x06, 0x00, 0, 0}), &dir, &node, &m).ok());
  EXPECT_EQ(dir, SdoDirection::kRequest);
  EXPECT_EQ(m.command, SdoCommand::kDownloadRequest);
  EXPECT_EQ(m.size, 2);
  EXPECT_EQ(m.value, 6u);
}

TEST(CanOpenProtocol, SdoMalformedFramesAreRejectedWithTheFrame) {
  SdoDirection dir;
  uint8_t node = 0;
  SdoMessage m;
  m.index = 0x4242;
  Status st = DecodeSdo(Frame(0x581, {0x60, 0x40, 0x60, 0x00}), &dir, &node, &m);
  EXPECT_EQ(st.code(), StatusCode::kSizeMismatch);
  EXPECT_NE(st.message().find("0x581 [4]"), std::string::npos) << st.message();
  EXPECT_EQ(m.index, 0x4242);  // untouched
  // Segmented-transfer initiate (0x21) and a server specifier in a request.
  st = DecodeSdo(Frame(0x601, {0x21, 0x00, 0x10, 0x00, 8, 0, 0, 0}), &dir, &node, &m);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("unknown SDO command specifier 0x21"), std::string::npos)
      << st.message();
  EXPECT_EQ(DecodeSdo(Frame(0x601, {0x60, 0x40, 0x60, 0, 0, 0, 0, 0}), &dir, &node, &m).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeSdo(Frame(0x581, {0x2B, 0x40, 0x60, 0, 0, 0, 0, 0}), &dir, &node, &m).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeSdo(Frame(0x600, {0x40, 0x41, 0x60, 0, 0, 0, 0, 0}), &dir, &node, &m).code(),
            StatusCode::kInvalidArgument);  // node 0
  EXPECT_EQ(DecodeSdo(Frame(0x181, {0x40, 0x41, 0x60, 0, 0, 0, 0, 0}), &dir, &node, &m).code(),
            StatusCode::kInvalidArgument);
  CanFrame ext = Frame(0x601, {0x40, 0x41, 0x60, 0, 0, 0, 0, 0});
  ext.extended = true;
  EXPECT_EQ(DecodeSdo(ext, &dir, &node, &m).code(), StatusCode::kInvalidArgument);

  CanFrame f;
  EXPECT_EQ(EncodeSdo(SdoDirection::kRequest, 1, SdoWrite(0x6040, 0, 0x10000, 2), &f).code(),
            StatusCode::kInvalidArgument);  // wider than 2 bytes
  EXPECT_EQ(EncodeSdo(SdoDirection::kRequest, 1, SdoWrite(0x6040, 0, 1, 5), &f).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeSdo(SdoDirection::kRequest, 1, SdoWriteAck(0x6040, 0), &f).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeSdo(SdoDirection::kReply, 1, SdoRead(0x6041, 0), &f).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeSdo(SdoDirection::kRequest, 0, SdoRead(0x6041, 0), &f).code(),
            StatusCode::kInvalidArgument);
}

TEST(CanOpenProtocol, SdoAbortCodeNames) {
  EXPECT_STREQ(SdoAbortName(0x06020000), "object does not exist in the object dictionary");
  EXPECT_STREQ(SdoAbortName(0x06090011), "sub-index does not exist");
  EXPECT_STREQ(SdoAbortName(0x06070010),
               "data type does not match, length of service parameter does not match");
  EXPECT_STREQ(SdoAbortName(0x06010002), "attempt to write a read only object");
  EXPECT_STREQ(SdoAbortName(0x06090030), "invalid value for parameter");
  EXPECT_STREQ(SdoAbortName(0x05040000), "SDO protocol timed out");
  EXPECT_STREQ(SdoAbortName(0x08000022),
               "data cannot be transferred or stored to the application because of the present "
               "device state");
  EXPECT_STREQ(SdoAbortName(0x12345678), "unknown abort code");
  EXPECT_EQ(DescribeAbort(0x06020000),
            "0x06020000 (object does not exist in the object dictionary)");
}

// ---- CiA 402

TEST(CanOpenCia402, StatuswordDecodesWithStandardMasks) {
  EXPECT_EQ(DecodeStatusword(0x0000), Cia402State::kNotReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0250), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(DecodeStatusword(0x0231), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0233), Cia402State::kSwitchedOn);
  EXPECT_EQ(DecodeStatusword(0x0637), Cia402State::kOperationEnabled);
  EXPECT_EQ(DecodeStatusword(0x0217), Cia402State::kQuickStopActive);
  EXPECT_EQ(DecodeStatusword(0x021F), Cia402State::kFaultReactionActive);
  EXPECT_EQ(DecodeStatusword(0x0208), Cia402State::kFault);
  EXPECT_EQ(DecodeStatusword(0x0228), Cia402State::kFault);  // bit 5 is outside 0x4F
  EXPECT_EQ(DecodeStatusword(0x0001), Cia402State::kUnknown);
  // The reference's tests: operation enabled (sw & 0x6F) == 0x27, fault (sw & 0x4F) == 0x08.
  for (int s = 0; s <= static_cast<int>(Cia402State::kFault); ++s) {
    const auto state = static_cast<Cia402State>(s);
    const uint16_t sw = StatusBits(state) | kStatusRemote | kStatusVoltageEnabled;
    EXPECT_EQ(DecodeStatusword(sw), state) << Cia402StateName(state);
    EXPECT_EQ((sw & 0x6F) == 0x27, state == Cia402State::kOperationEnabled);
    EXPECT_EQ((sw & 0x4F) == 0x08, state == Cia402State::kFault);
  }
}

TEST(CanOpenCia402, ControlwordDrivesTheStateMachine) {
  namespace cw = controlword;
  EXPECT_EQ(cw::kShutdown, 0x06);
  EXPECT_EQ(cw::kSwitchOn, 0x07);
  EXPECT_EQ(cw::kEnableOperation, 0x0F);
  EXPECT_EQ(cw::kFaultReset, 0x80);
  EXPECT_EQ(cw::kDisableVoltage, 0x00);
  EXPECT_EQ(cw::kQuickStop, 0x02);
  using S = Cia402State;
  S s = S::kSwitchOnDisabled;
  s = NextState(s, cw::kSwitchOn, 0);  // not valid here: unchanged
  EXPECT_EQ(s, S::kSwitchOnDisabled);
  s = NextState(s, cw::kShutdown, 0);
  EXPECT_EQ(s, S::kReadyToSwitchOn);
  s = NextState(s, cw::kSwitchOn, cw::kShutdown);
  EXPECT_EQ(s, S::kSwitchedOn);
  s = NextState(s, cw::kEnableOperation, cw::kSwitchOn);
  EXPECT_EQ(s, S::kOperationEnabled);
  EXPECT_EQ(NextState(S::kOperationEnabled, cw::kSwitchOn, 0x0F), S::kSwitchedOn);
  EXPECT_EQ(NextState(S::kOperationEnabled, cw::kShutdown, 0x0F), S::kReadyToSwitchOn);
  EXPECT_EQ(NextState(S::kOperationEnabled, cw::kQuickStop, 0x0F), S::kQuickStopActive);
  EXPECT_EQ(NextState(S::kOperationEnabled, cw::kDisableVoltage, 0x0F), S::kSwitchOnDisabled);
  EXPECT_EQ(NextState(S::kQuickStopActive, cw::kEnableOperation, 0x02), S::kOperationEnabled);
  EXPECT_EQ(NextState(S::kReadyToSwitchOn, cw::kEnableOperation, 0x06), S::kOperationEnabled);
  // Fault: only the rising edge of bit 7 resets; nothing else leaves it.
  EXPECT_EQ(NextState(S::kFault, cw::kEnableOperation, 0x0F), S::kFault);
  EXPECT_EQ(NextState(S::kFault, cw::kFaultReset, 0x0F), S::kSwitchOnDisabled);
  EXPECT_EQ(NextState(S::kFault, cw::kFaultReset, cw::kFaultReset), S::kFault);
  EXPECT_EQ(NextState(S::kOperationEnabled, cw::kFaultReset, 0x0F), S::kOperationEnabled);
}

// ---- SDO client against a hand-played server on a loopback bus

class SdoClientTest : public ::testing::Test {
 protected:
  SdoClientTest() : host_(bus_.Connect()), server_(bus_.Connect()), client_(host_.get(), 5) {}

  // Everything the client sent since the last call.
  std::vector<CanFrame> Requests() {
    std::vector<CanFrame> got;
    EXPECT_TRUE(server_->Receive(&got).ok());
    return got;
  }
  void Reply(const SdoMessage& m) {
    ASSERT_TRUE(server_->Send(Sdo(SdoDirection::kReply, 5, m)).ok());
  }
  // Feeds what arrived at the host to the client.
  void Deliver(double now) {
    std::vector<CanFrame> got;
    ASSERT_TRUE(host_->Receive(&got).ok());
    for (const CanFrame& f : got) EXPECT_TRUE(client_.HandleFrame(f, now));
  }

  LoopbackBus bus_;
  std::unique_ptr<FrameTransport> host_, server_;
  SdoClient client_;
};

TEST_F(SdoClientTest, ReadAndWriteOneOutstandingAtATime) {
  uint64_t read_id = 0, write_id = 0;
  ASSERT_TRUE(client_.Read(0x6041, 0, 7, &read_id).ok());
  ASSERT_TRUE(client_.Write(0x6040, 0, 0x0F, 2, 8, &write_id).ok());
  EXPECT_EQ(client_.pending(), 2u);
  ASSERT_TRUE(client_.Poll(0.0).ok());
  auto req = Requests();
  ASSERT_EQ(req.size(), 1u);  // the write waits for the read's reply
  EXPECT_EQ(req[0], Frame(0x605, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
  Reply(SdoReadReply(0x6041, 0, 0x0237, 2));
  Deliver(0.01);  // completes the read and sends the write at once
  req = Requests();
  ASSERT_EQ(req.size(), 1u);
  EXPECT_EQ(req[0], Frame(0x605, {0x2B, 0x40, 0x60, 0x00, 0x0F, 0, 0, 0}));
  Reply(SdoWriteAck(0x6040, 0));
  Deliver(0.02);
  EXPECT_TRUE(client_.idle());

  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.id, read_id);
  EXPECT_EQ(r.tag, 7u);
  EXPECT_FALSE(r.write);
  EXPECT_EQ(r.value, 0x0237u);
  EXPECT_EQ(r.size, 2);
  EXPECT_DOUBLE_EQ(r.finished, 0.01);
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_TRUE(r.status.ok());
  EXPECT_EQ(r.id, write_id);
  EXPECT_TRUE(r.write);
  EXPECT_FALSE(client_.PopResult(&r));
}

TEST_F(SdoClientTest, TimeoutAfterRetriesIsKTimeout) {
  ASSERT_TRUE(client_.Read(0x1000, 0).ok());
  int sent = 0;
  SdoResult r;
  double now = 0.0;
  for (; now < 1.0 && !client_.PopResult(&r); now += 0.01) {
    ASSERT_TRUE(client_.Poll(now).ok());
    sent += static_cast<int>(Requests().size());
  }
  EXPECT_EQ(sent, 3);  // first try + 2 retries (defaults)
  EXPECT_EQ(r.status.code(), StatusCode::kTimeout);
  EXPECT_EQ(r.tries, 3);
  EXPECT_NEAR(r.finished, 0.3, 0.011);  // 3 x 0.1 s
  EXPECT_NE(r.status.message().find("SDO read 0x1000:00 node 5"), std::string::npos)
      << r.status.message();
}

TEST_F(SdoClientTest, RetryRecoversALostRequest) {
  ASSERT_TRUE(client_.Write(0x1017, 0, 100, 2).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());
  EXPECT_EQ(Requests().size(), 1u);  // "lost"
  ASSERT_TRUE(client_.Poll(0.1).ok());
  ASSERT_EQ(Requests().size(), 1u);  // retry
  Reply(SdoWriteAck(0x1017, 0));
  Deliver(0.11);
  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_TRUE(r.status.ok());
  EXPECT_EQ(r.tries, 2);
}

TEST_F(SdoClientTest, LateDuplicateOfARetriedRequestDoesNotHitTheNextOne) {
  ASSERT_TRUE(client_.Write(0x1017, 0, 100, 2).ok());
  ASSERT_TRUE(client_.Read(0x6041, 0).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());
  ASSERT_TRUE(client_.Poll(0.1).ok());  // slow server: the write is sent twice
  EXPECT_EQ(Requests().size(), 2u);
  Reply(SdoWriteAck(0x1017, 0));
  Deliver(0.11);                  // completes the write, sends the read
  Reply(SdoWriteAck(0x1017, 0));  // the answer to the retry
  Deliver(0.12);
  EXPECT_EQ(client_.unexpected_replies(), 1u);
  EXPECT_EQ(client_.pending(), 1u);  // the read is still waiting for its own reply
  Reply(SdoReadReply(0x6041, 0, 0x0237, 2));
  Deliver(0.13);
  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_TRUE(r.status.ok());
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.value, 0x0237u);
}

TEST_F(SdoClientTest, ReplyToACancelledRequestDoesNotHitTheNextOne) {
  ASSERT_TRUE(client_.Read(0x603F, 0).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());  // on the wire
  client_.Cancel(0.0);
  ASSERT_TRUE(client_.Write(0x6040, 0, 0x80, 2).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());
  Reply(SdoReadReply(0x603F, 0, 0x2310, 2));  // the server answers the cancelled read
  Deliver(0.01);
  EXPECT_EQ(client_.unexpected_replies(), 1u);
  Reply(SdoWriteAck(0x6040, 0));
  Deliver(0.02);
  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_EQ(r.status.code(), StatusCode::kInternal);  // the cancelled read
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_TRUE(r.status.ok()) << r.status.message();
}

TEST_F(SdoClientTest, AbortIsKIoWithTheCodeName) {
  ASSERT_TRUE(client_.Write(0x6083, 3, 200, 4).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());
  (void)Requests();
  Reply(SdoAbortMessage(0x6083, 3, kAbortNoSubindex));
  Deliver(0.01);
  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_EQ(r.status.code(), StatusCode::kIo);
  EXPECT_NE(r.status.message().find("0x6083:03"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("0x06090011 (sub-index does not exist)"), std::string::npos)
      << r.status.message();
}

TEST_F(SdoClientTest, MismatchedReplyIsKInvalidArgument) {
  ASSERT_TRUE(client_.Read(0x6041, 0).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());
  Reply(SdoReadReply(0x6061, 0, 3, 1));  // another object
  Deliver(0.01);
  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status.message().find("reply is for 0x6061:00"), std::string::npos)
      << r.status.message();

  ASSERT_TRUE(client_.Write(0x6040, 0, 6, 2).ok());
  ASSERT_TRUE(client_.Poll(0.02).ok());
  Reply(SdoReadReply(0x6040, 0, 6, 2));  // an upload reply to a download: wrong kind
  Deliver(0.03);
  ASSERT_TRUE(client_.PopResult(&r));
  EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status.message().find("wrong kind"), std::string::npos) << r.status.message();
}

TEST_F(SdoClientTest, SizeUnspecifiedReplyAcceptedAndStrayRepliesCounted) {
  ASSERT_TRUE(client_.Read(0x606C, 1).ok());
  ASSERT_TRUE(client_.Poll(0.0).ok());
  ASSERT_TRUE(server_->Send(Frame(0x585, {0x42, 0x6C, 0x60, 0x01, 0xF0, 0xD8, 0xFF, 0xFF})).ok());
  Deliver(0.01);
  SdoResult r;
  ASSERT_TRUE(client_.PopResult(&r));
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(static_cast<int32_t>(r.value), -10000);
  EXPECT_EQ(r.size, 0);
  Reply(SdoWriteAck(0x6040, 0));  // nothing outstanding
  Deliver(0.02);
  EXPECT_EQ(client_.unexpected_replies(), 1u);
  EXPECT_FALSE(client_.PopResult(&r));
  // Another node's reply is not ours.
  EXPECT_FALSE(client_.HandleFrame(Frame(0x586, {0x60, 0, 0, 0, 0, 0, 0, 0}), 0.03));
}

TEST_F(SdoClientTest, WriteLatestReplacesAQueuedSetpoint) {
  ASSERT_TRUE(client_.Read(0x6041, 0).ok());  // outstanding
  uint64_t a = 0, b = 0;
  ASSERT_TRUE(client_.WriteLatest(0x60FF, 1, 10, 4, 3, &a).ok());
  ASSERT_TRUE(client_.WriteLatest(0x60FF, 1, 20, 4, 3, &b).ok());
  EXPECT_EQ(a, b);
  EXPECT_EQ(client_.pending(), 2u);
  ASSERT_TRUE(client_.Poll(0.0).ok());
  (void)Requests();
  Reply(SdoReadReply(0x6041, 0, 0x0237, 2));
  Deliver(0.01);
  auto req = Requests();
  ASSERT_EQ(req.size(), 1u);
  EXPECT_EQ(req[0], Frame(0x605, {0x23, 0xFF, 0x60, 0x01, 20, 0, 0, 0}));  // the newest value
  // Once sent, a new setpoint queues behind it (the one on the wire cannot change).
  ASSERT_TRUE(client_.WriteLatest(0x60FF, 1, 30, 4, 3, &b).ok());
  EXPECT_NE(a, b);
  EXPECT_EQ(client_.pending(), 2u);
}

TEST_F(SdoClientTest, BadRequestsAndFullQueue) {
  EXPECT_EQ(client_.Write(0x6040, 0, 1, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(client_.Write(0x6040, 0, 0x1FF, 1).code(), StatusCode::kInvalidArgument);
  SdoClientOptions opt;
  opt.max_queue = 2;
  SdoClient small(host_.get(), 5, opt);
  ASSERT_TRUE(small.Read(0x6041, 0).ok());
  ASSERT_TRUE(small.Read(0x6041, 0).ok());
  EXPECT_EQ(small.Read(0x6041, 0).code(), StatusCode::kBufferTooSmall);
  small.Cancel(0.0);
  SdoResult r;
  ASSERT_TRUE(small.PopResult(&r));
  EXPECT_EQ(r.status.code(), StatusCode::kInternal);
  EXPECT_TRUE(small.idle());
}

}  // namespace
}  // namespace intentnav::can
