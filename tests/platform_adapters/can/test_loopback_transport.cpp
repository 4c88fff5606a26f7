#include "intentnav/can/loopback_transport.h"

#include <gtest/gtest.h>

#include <thread>

namespace intentnav::can {
namespace {

CanFrame Frame(uint32_t id, uint8_t dlc, uint8_t first = 0) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<uint8_t>(first + i);
  return f;
}

TEST(LoopbackTransport, FrameReachesEveryOtherEndpointButNotSender) {
  LoopbackBus bus;
  auto a = bus.Connect(), b = bus.Connect(), c = bus.Connect();
  ASSERT_TRUE(a->Send(Frame(0x111, 3, 7)).ok());
  std::vector<CanFrame> ra, rb, rc;
  ASSERT_TRUE(a->Receive(&ra).ok());
  ASSERT_TRUE(b->Receive(&rb).ok());
  ASSERT_TRUE(c->Receive(&rc).ok());
  EXPECT_TRUE(ra.empty());
  ASSERT_EQ(rb.size(), 1u);
  ASSERT_EQ(rc.size(), 1u);
  EXPECT_EQ(rb[0], Frame(0x111, 3, 7));
  EXPECT_EQ(a->Health().tx_frames, 1u);
  EXPECT_EQ(b->Health().rx_frames, 1u);
  EXPECT_EQ(b->Health().state, BusState::kActive);
}

TEST(LoopbackTransport, InvalidFrameIsRejectedWithItsDescription) {
  LoopbackBus bus;
  auto a = bus.Connect();
  CanFrame f = Frame(0x800, 1);  // 12 bits in an 11-bit id
  Status st = a->Send(f);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("0x800"), std::string::npos) << st.message();
  CanFrame g = Frame(0x1, 0);
  g.dlc = 9;
  EXPECT_EQ(a->Send(g).code(), StatusCode::kInvalidArgument);
}

TEST(LoopbackTransport, BoundedQueueDropsAndCounts) {
  LoopbackBus bus(4);
  auto a = bus.Connect(), b = bus.Connect();
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(a->Send(Frame(0x10, 1, static_cast<uint8_t>(i))).ok());
  Status st = a->Send(Frame(0x10, 1));
  EXPECT_EQ(st.code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(a->Health().tx_dropped, 1u);
  EXPECT_EQ(a->Health().tx_frames, 4u);
  std::vector<CanFrame> rb;
  ASSERT_TRUE(b->Receive(&rb, 2).ok());  // max_frames respected
  EXPECT_EQ(rb.size(), 2u);
  ASSERT_TRUE(b->Receive(&rb).ok());
  ASSERT_EQ(rb.size(), 4u);
  EXPECT_EQ(rb[3].data[0], 3);  // order preserved
  EXPECT_TRUE(a->Send(Frame(0x10, 1)).ok());
}

TEST(LoopbackTransport, BusOffBlocksSendAndRestartIsCounted) {
  LoopbackBus bus;
  auto a = bus.Connect(), b = bus.Connect();
  bus.SetBusOff(true);
  EXPECT_EQ(a->Health().state, BusState::kBusOff);
  EXPECT_EQ(a->Send(Frame(0x1, 0)).code(), StatusCode::kNotReady);
  bus.SetBusOff(false);
  EXPECT_EQ(a->Health().state, BusState::kActive);
  EXPECT_EQ(a->Health().restarts, 1u);
  EXPECT_TRUE(a->Send(Frame(0x1, 0)).ok());
}

TEST(LoopbackTransport, ClosedEndpointIsNotReadyAndLeavesTheBus) {
  LoopbackBus bus(2);
  auto a = bus.Connect(), b = bus.Connect();
  b->Close();
  EXPECT_EQ(b->Health().state, BusState::kClosed);
  EXPECT_EQ(b->Send(Frame(0x1, 0)).code(), StatusCode::kNotReady);
  std::vector<CanFrame> r;
  EXPECT_EQ(b->Receive(&r).code(), StatusCode::kNotReady);
  // b no longer has a queue to fill, so a's sends never overflow.
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(a->Send(Frame(0x1, 0)).ok());
}

TEST(LoopbackTransport, ConcurrentSendersLoseNothing) {
  LoopbackBus bus(100000);
  auto rx = bus.Connect();
  auto t1 = bus.Connect(), t2 = bus.Connect();
  auto worker = [](FrameTransport* t, uint32_t id) {
    for (int i = 0; i < 2000; ++i) ASSERT_TRUE(t->Send(Frame(id, 1)).ok());
  };
  std::thread a(worker, t1.get(), 0x100), b(worker, t2.get(), 0x200);
  std::vector<CanFrame> got;
  while (got.size() < 4000) ASSERT_TRUE(rx->Receive(&got).ok());
  a.join();
  b.join();
  EXPECT_EQ(got.size(), 4000u);
  EXPECT_EQ(rx->Health().rx_frames, 4000u);
}

}  // namespace
}  // namespace intentnav::can
