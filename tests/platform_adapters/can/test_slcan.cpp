#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "intentnav/can/slcan_codec.h"
#include "intentnav/can/slcan_transport.h"

namespace intentnav::can {
namespace {

CanFrame Frame(uint32_t id, bool ext, bool rtr, uint8_t dlc, std::array<uint8_t, 8> d = {}) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.remote = rtr;
  f.dlc = dlc;
  if (!rtr) f.data = d;
  return f;
}

std::vector<SlcanEvent> FeedAll(SlcanDecoder* dec, const std::string& s) {
  std::vector<SlcanEvent> ev;
  dec->Feed(s.data(), s.size(), &ev);
  return ev;
}

// ---- codec ----

TEST(SlcanCodec, EncodesAllFrameKinds) {
  EXPECT_EQ(EncodeFrame(Frame(0x123, false, false, 3, {0x11, 0x22, 0xAB})), "t12331122AB\r");
  EXPECT_EQ(EncodeFrame(Frame(0x7FF, false, false, 0)), "t7FF0\r");
  EXPECT_EQ(EncodeFrame(Frame(0x18FF50E5, true, false, 2, {0xDE, 0xAD})), "T18FF50E52DEAD\r");
  EXPECT_EQ(EncodeFrame(Frame(0x001, false, true, 4)), "r0014\r");
  EXPECT_EQ(EncodeFrame(Frame(0x1ABCDEF, true, true, 8)), "R01ABCDEF8\r");
  EXPECT_EQ(EncodeFrame(Frame(0x800, false, false, 0)), "");  // invalid id
}

TEST(SlcanCodec, BitrateCommands) {
  std::string cmd;
  ASSERT_TRUE(BitrateCommand(500000, &cmd).ok());
  EXPECT_EQ(cmd, "S6\r");
  ASSERT_TRUE(BitrateCommand(10000, &cmd).ok());
  EXPECT_EQ(cmd, "S0\r");
  ASSERT_TRUE(BitrateCommand(1000000, &cmd).ok());
  EXPECT_EQ(cmd, "S8\r");
  Status st = BitrateCommand(333333, &cmd);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("333333"), std::string::npos);
  std::vector<std::string> seq;
  ASSERT_TRUE(OpenSequence(250000, &seq).ok());
  EXPECT_EQ(seq, (std::vector<std::string>{"C\r", "S5\r", "O\r"}));
  EXPECT_EQ(OpenSequence(42, &seq).code(), StatusCode::kInvalidArgument);
  EXPECT_STREQ(CloseCommand(), "C\r");
}

TEST(SlcanCodec, DecodeRoundTripsEncode) {
  const CanFrame frames[] = {Frame(0x123, false, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}),
                             Frame(0x1FFFFFFF, true, false, 1, {0xFF}),
                             Frame(0x7FF, false, true, 2), Frame(0x0, true, true, 0)};
  for (const CanFrame& f : frames) {
    std::string line = EncodeFrame(f);
    line.pop_back();  // CR
    CanFrame back;
    ASSERT_TRUE(DecodeLine(line, &back).ok()) << line;
    EXPECT_EQ(back, f) << line;
  }
}

TEST(SlcanCodec, DecodeToleratesTimestampAndLowercase) {
  CanFrame f;
  ASSERT_TRUE(DecodeLine("t1232aabbEA60", &f).ok());  // 4-digit timestamp suffix
  EXPECT_EQ(f, Frame(0x123, false, false, 2, {0xAA, 0xBB}));
  ASSERT_TRUE(DecodeLine("r12381234", &f).ok());
  EXPECT_TRUE(f.remote);
  EXPECT_EQ(f.dlc, 8);
}

TEST(SlcanCodec, MalformedLinesHaveSpecificMessages) {
  struct Case {
    const char* line;
    const char* why;
  } cases[] = {
      {"x1230", "bad frame type"},    {"t12G0", "bad hex in identifier"},
      {"T200000000", "out of range"}, {"t1239", "DLC > 8"},
      {"t1232AA", "length mismatch"}, {"t1231AAB", "length mismatch"},
      {"t1231ZZ", "bad hex in data"}, {"t12", "too short"},
  };
  for (const Case& c : cases) {
    CanFrame f;
    Status st = DecodeLine(c.line, &f);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << c.line;
    EXPECT_NE(st.message().find(c.why), std::string::npos) << c.line << ": " << st.message();
  }
}

TEST(SlcanDecoder, LinesSplitAcrossChunks) {
  SlcanDecoder dec;
  const std::string stream = "t1232AABB\rT000001000\r\r";
  std::vector<SlcanEvent> ev;
  for (char c : stream) dec.Feed(&c, 1, &ev);  // one byte at a time
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].kind, SlcanEvent::Kind::kFrame);
  EXPECT_EQ(ev[0].frame, Frame(0x123, false, false, 2, {0xAA, 0xBB}));
  EXPECT_EQ(ev[1].kind, SlcanEvent::Kind::kFrame);
  EXPECT_EQ(ev[1].frame, Frame(0x100, true, false, 0));
  EXPECT_EQ(ev[2].kind, SlcanEvent::Kind::kAck);
}

TEST(SlcanDecoder, AcksBellsAndResyncAfterMalformed) {
  SlcanDecoder dec;
  auto ev = FeedAll(&dec,
                    "\r\a"
                    "t12X1\r"
                    "q\r"
                    "t1239\r"
                    "t1231AA\r"
                    "z\r");
  ASSERT_EQ(ev.size(), 7u);
  EXPECT_EQ(ev[0].kind, SlcanEvent::Kind::kAck);
  EXPECT_EQ(ev[1].kind, SlcanEvent::Kind::kDeviceError);
  EXPECT_EQ(ev[2].kind, SlcanEvent::Kind::kMalformed);
  EXPECT_NE(ev[2].error.find("bad hex"), std::string::npos) << ev[2].error;
  EXPECT_EQ(ev[3].kind, SlcanEvent::Kind::kMalformed);
  EXPECT_NE(ev[3].error.find("bad frame type"), std::string::npos) << ev[3].error;
  EXPECT_EQ(ev[4].kind, SlcanEvent::Kind::kMalformed);
  EXPECT_NE(ev[4].error.find("DLC > 8"), std::string::npos) << ev[4].error;
  EXPECT_EQ(ev[5].kind, SlcanEvent::Kind::kFrame);
  EXPECT_EQ(ev[5].frame.data[0], 0xAA);
  EXPECT_EQ(ev[6].kind, SlcanEvent::Kind::kAck);
}

TEST(SlcanDecoder, OverlongLineIsDroppedAndDecoderRecovers) {
  SlcanDecoder dec;
  auto ev = FeedAll(&dec, std::string(200, '1') + "\rt0010\r");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, SlcanEvent::Kind::kMalformed);
  EXPECT_EQ(ev[1].kind, SlcanEvent::Kind::kFrame);
  EXPECT_EQ(ev[1].frame.id, 1u);
}

// ---- transport over a pseudo-terminal ----

// Master side of a pty plays the adapter; the slave side is what the transport opens.
class Pty {
 public:
  Pty() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return;
    const char* name = ptsname(master_);
    if (name == nullptr) return;
    slave_path_ = name;
    // Raw mode on the master side too, so nothing echoes or translates CR.
    termios tio{};
    if (tcgetattr(master_, &tio) == 0) {
      cfmakeraw(&tio);
      tcsetattr(master_, TCSANOW, &tio);
    }
  }
  ~Pty() {
    if (master_ >= 0) ::close(master_);
  }
  bool ok() const { return master_ >= 0 && !slave_path_.empty(); }
  int master() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }
  // A raw-mode slave descriptor for the fd constructor.
  int OpenRawSlave() {
    int fd = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY);
    if (fd < 0) return -1;
    termios tio{};
    tcgetattr(fd, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd, TCSANOW, &tio);
    return fd;
  }
  void Write(const std::string& s) {
    ASSERT_EQ(::write(master_, s.data(), s.size()), (ssize_t)s.size());
  }
  // Reads until `n` bytes arrived or `ms` passed.
  std::string Read(std::size_t n, int ms = 1000) {
    std::string out;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 20) > 0) {
        char buf[256];
        ssize_t r = ::read(master_, buf, std::min(sizeof buf, n - out.size()));
        if (r > 0) out.append(buf, static_cast<std::size_t>(r));
      }
    }
    return out;
  }

 private:
  int master_ = -1;
  std::string slave_path_;
};

// Fake adapter: answers each CR-terminated command with `reply_for(command)`.
template <typename F>
std::thread FakeDevice(Pty* pty, int commands, F reply_for, std::vector<std::string>* seen) {
  return std::thread([=]() {
    std::string line;
    int done = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (done < commands && std::chrono::steady_clock::now() < deadline) {
      std::string c = pty->Read(1, 50);
      if (c.empty()) continue;
      if (c[0] != '\r') {
        line += c;
        continue;
      }
      seen->push_back(line);
      std::string reply = reply_for(line);
      if (::write(pty->master(), reply.data(), reply.size()) < 0) return;
      line.clear();
      ++done;
    }
  });
}

std::vector<CanFrame> ReceiveFor(SlcanTransport* t, std::size_t want, int ms = 1000) {
  std::vector<CanFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (got.size() < want && std::chrono::steady_clock::now() < deadline) {
    EXPECT_TRUE(t->Receive(&got).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return got;
}

TEST(SlcanTransport, OpenSequenceThenFramesBothWays) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  std::vector<std::string> seen;
  std::thread dev = FakeDevice(
      &pty, 3, [](const std::string&) { return std::string("\r"); }, &seen);
  SlcanTransport t;
  Status st = t.Open(pty.slave_path(), 500000);
  dev.join();
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(seen, (std::vector<std::string>{"C", "S6", "O"}));
  EXPECT_EQ(t.Health().state, BusState::kActive);

  // Transport -> device: exact ASCII.
  ASSERT_TRUE(t.Send(Frame(0x111, false, false, 2, {0x01, 0xFE})).ok());
  ASSERT_TRUE(t.Send(Frame(0x18FF50E5, true, true, 8)).ok());
  const std::string expect = "t111201FE\rR18FF50E58\r";
  EXPECT_EQ(pty.Read(expect.size()), expect);
  EXPECT_EQ(t.Health().tx_frames, 2u);

  // Device -> transport, split across writes.
  pty.Write("t2213A");
  pty.Write("BBCC");
  pty.Write("D\rT0000");
  pty.Write("12340\r");
  auto got = ReceiveFor(&t, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], Frame(0x221, false, false, 3, {0xAB, 0xBC, 0xCD}));
  EXPECT_EQ(got[1], Frame(0x1234, true, false, 0));
  EXPECT_GT(got[0].stamp, 0.0);
  EXPECT_EQ(t.Health().rx_frames, 2u);

  t.Close();
  EXPECT_EQ(pty.Read(2), "C\r");
  EXPECT_EQ(t.Health().state, BusState::kClosed);
  EXPECT_EQ(t.Send(Frame(1, false, false, 0)).code(), StatusCode::kNotReady);
}

TEST(SlcanTransport, BellForBitrateFailsOpen) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  std::vector<std::string> seen;
  std::thread dev = FakeDevice(
      &pty, 2, [](const std::string& c) { return std::string(c == "S6" ? "\a" : "\r"); }, &seen);
  SlcanTransport t;
  Status st = t.Open(pty.slave_path(), 500000);
  dev.join();
  EXPECT_EQ(st.code(), StatusCode::kIo);
  EXPECT_NE(st.message().find("slcan device refused 'S6'"), std::string::npos) << st.message();
  EXPECT_EQ(t.Health().state, BusState::kClosed);
}

TEST(SlcanTransport, SilentDeviceTimesOut) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  SlcanOptions opt;
  opt.reply_timeout_ms = 50;
  SlcanTransport t;
  Status st = t.Open(pty.slave_path(), 500000, opt);
  EXPECT_EQ(st.code(), StatusCode::kTimeout) << st.message();
  EXPECT_NE(st.message().find("'C'"), std::string::npos) << st.message();
}

TEST(SlcanTransport, OpenErrors) {
  SlcanTransport t;
  EXPECT_EQ(t.Open("/nonexistent/ttyACM9", 500000).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(t.Open("/dev/null", 500000).code(), StatusCode::kIo);  // not a tty
  Pty pty;
  ASSERT_TRUE(pty.ok());
  EXPECT_EQ(t.Open(pty.slave_path(), 123).code(), StatusCode::kInvalidArgument);
}

TEST(SlcanTransport, MalformedLinesCountedAndDoNotStopLaterFrames) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  int fd = pty.OpenRawSlave();
  ASSERT_GE(fd, 0);
  SlcanTransport t(fd, SlcanOptions{});  // already-open device
  pty.Write("t1239\rxyz\rt0011AA\r\at12G0\rt0020\r");
  auto got = ReceiveFor(&t, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], Frame(0x001, false, false, 1, {0xAA}));
  EXPECT_EQ(got[1], Frame(0x002, false, false, 0));
  BusHealth h = t.Health();
  EXPECT_EQ(h.error_frames, 4u);  // DLC>8, bad type, BEL, bad hex
  EXPECT_NE(h.last_error.find("bad hex"), std::string::npos) << h.last_error;
  CanFrame bad = Frame(0x1, false, false, 0);
  bad.dlc = 9;
  Status st = t.Send(bad);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("[9]"), std::string::npos) << st.message();
}

TEST(SlcanTransport, ReceiveHonoursMaxFrames) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  int fd = pty.OpenRawSlave();
  ASSERT_GE(fd, 0);
  SlcanTransport t(fd, SlcanOptions{});
  pty.Write("t0010\rt0020\rt0030\r");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::vector<CanFrame> got;
  ASSERT_TRUE(t.Receive(&got, 2).ok());
  EXPECT_EQ(got.size(), 2u);
  ASSERT_TRUE(t.Receive(&got).ok());
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2].id, 3u);
}

TEST(SlcanTransport, FullDeviceBufferDropsAfterBackOff) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  int fd = pty.OpenRawSlave();
  ASSERT_GE(fd, 0);
  SlcanOptions opt;
  opt.send_retries = 2;
  SlcanTransport t(fd, opt);
  // Nobody reads the master: the pty buffer fills and writes return EAGAIN.
  Status st;
  for (int i = 0; i < 100000 && st.ok(); ++i) {
    st = t.Send(Frame(0x123, false, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}));
  }
  EXPECT_EQ(st.code(), StatusCode::kBufferTooSmall) << st.message();
  EXPECT_GE(t.Health().tx_dropped, 1u);
}

}  // namespace
}  // namespace intentnav::can
