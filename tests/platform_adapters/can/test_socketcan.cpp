#include "intentnav/can/socketcan_transport.h"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

namespace intentnav::can {
namespace {

can_frame ErrorFrame(uint32_t cls, uint8_t crtl = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | cls;
  f.can_dlc = CAN_ERR_DLC;
  f.data[1] = crtl;
  return f;
}

TEST(SocketCanFrame, StandardDataFrameRoundTrip) {
  CanFrame f;
  f.id = 0x123;
  f.dlc = 3;
  f.data = {1, 2, 3};
  can_frame k{};
  ASSERT_TRUE(ToKernelFrame(f, &k).ok());
  EXPECT_EQ(k.can_id, 0x123u);
  EXPECT_EQ(k.can_dlc, 3);
  EXPECT_EQ(k.data[2], 3);
  CanFrame back;
  ASSERT_TRUE(FromKernelFrame(k, &back).ok());
  EXPECT_EQ(back, f);
}

TEST(SocketCanFrame, ExtendedAndRemoteFlags) {
  CanFrame f;
  f.id = 0x18FF50E5;
  f.extended = true;
  f.remote = true;
  f.dlc = 8;
  can_frame k{};
  ASSERT_TRUE(ToKernelFrame(f, &k).ok());
  EXPECT_EQ(k.can_id, 0x18FF50E5u | CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_EQ(k.can_dlc, 8);
  EXPECT_EQ(k.data[0], 0);  // remote frames carry no data
  CanFrame back;
  ASSERT_TRUE(FromKernelFrame(k, &back).ok());
  EXPECT_TRUE(back.extended);
  EXPECT_TRUE(back.remote);
  EXPECT_EQ(back.id, 0x18FF50E5u);
}

TEST(SocketCanFrame, InvalidAndErrorFramesRejected) {
  CanFrame f;
  f.id = 0x800;  // too big for 11 bits
  can_frame k{};
  Status st = ToKernelFrame(f, &k);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("0x800"), std::string::npos);
  CanFrame out;
  EXPECT_EQ(FromKernelFrame(ErrorFrame(CAN_ERR_BUSOFF), &out).code(), StatusCode::kInvalidArgument);
}

TEST(SocketCanFrame, FiltersSeparateStandardAndExtended) {
  uint32_t id = 0, mask = 0;
  ToKernelFilter({0x211, 0x7FF, false}, &id, &mask);
  EXPECT_EQ(id, 0x211u);
  EXPECT_EQ(mask, 0x7FFu | CAN_EFF_FLAG | CAN_RTR_FLAG);
  // The kernel rule (rx & mask) == (id & mask): an extended frame with the same low bits
  // must not match the 11-bit filter.
  const uint32_t ext_rx = 0x211u | CAN_EFF_FLAG;
  EXPECT_NE(ext_rx & mask, id & mask);
  EXPECT_EQ(0x211u & mask, id & mask);
  ToKernelFilter({0x18FF0000, 0x1FFF0000, true}, &id, &mask);
  EXPECT_EQ(id, 0x18FF0000u | CAN_EFF_FLAG);
  EXPECT_EQ(mask, 0x1FFF0000u | CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_EQ((0x18FF1234u | CAN_EFF_FLAG) & mask, id & mask);
}

TEST(SocketCanErrorFrame, BusOffThenRestart) {
  BusHealth h;
  h.state = BusState::kActive;
  ApplyErrorFrame(ErrorFrame(CAN_ERR_BUSOFF), &h);
  EXPECT_EQ(h.state, BusState::kBusOff);
  EXPECT_EQ(h.error_frames, 1u);
  EXPECT_NE(h.last_error.find("bus-off"), std::string::npos);
  ApplyErrorFrame(ErrorFrame(CAN_ERR_RESTARTED), &h);
  EXPECT_EQ(h.state, BusState::kActive);
  EXPECT_EQ(h.restarts, 1u);
  EXPECT_EQ(h.error_frames, 2u);
}

TEST(SocketCanErrorFrame, ControllerWarningAndPassive) {
  BusHealth h;
  h.state = BusState::kActive;
  ApplyErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING), &h);
  EXPECT_EQ(h.state, BusState::kWarning);
  ApplyErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_RX_WARNING), &h);
  EXPECT_EQ(h.state, BusState::kPassive);
  EXPECT_NE(h.last_error.find("passive"), std::string::npos);
  ApplyErrorFrame(ErrorFrame(CAN_ERR_ACK | CAN_ERR_PROT), &h);
  EXPECT_EQ(h.state, BusState::kPassive);  // no state information: unchanged
  EXPECT_NE(h.last_error.find("ACK"), std::string::npos);
  EXPECT_EQ(h.error_frames, 3u);
  EXPECT_EQ(h.restarts, 0u);
}

TEST(SocketCanErrorFrame, NonErrorFrameIgnored) {
  BusHealth h;
  can_frame f{};
  f.can_id = 0x123;
  ApplyErrorFrame(f, &h);
  EXPECT_EQ(h.error_frames, 0u);
}

TEST(SocketCanTransport, OpenReportsMissingKernelSupportOrUnknownInterface) {
  SocketCanTransport t;
  Status st = t.Open("nocan0");
  ASSERT_FALSE(st.ok());
  int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    EXPECT_EQ(st.code(), StatusCode::kNotReady) << st.message();
    EXPECT_NE(st.message().find("kernel has no CAN support"), std::string::npos) << st.message();
  } else {
    ::close(probe);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << st.message();
    EXPECT_NE(st.message().find("nocan0"), std::string::npos) << st.message();
  }
  EXPECT_EQ(t.Health().state, BusState::kClosed);
  CanFrame f;
  EXPECT_EQ(t.Send(f).code(), StatusCode::kNotReady);
  std::vector<CanFrame> r;
  EXPECT_EQ(t.Receive(&r).code(), StatusCode::kNotReady);
}

TEST(SocketCanTransport, RejectsBadInterfaceName) {
  SocketCanTransport t;
  EXPECT_EQ(t.Open("").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(t.Open(std::string(40, 'x')).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace intentnav::can
