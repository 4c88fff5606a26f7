#include "intentnav/can/slcan_transport.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

namespace intentnav::can {
namespace {

constexpr std::size_t kMaxPending = 4096;  // frames kept when the caller reads too slowly

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

std::string Printable(const std::string& cmd) {
  std::string s = cmd;
  while (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

SlcanTransport::SlcanTransport(int fd, SlcanOptions options) : fd_(fd), options_(options) {
  if (fd_ >= 0) {
    int flags = fcntl(fd_, F_GETFL, 0);
    if (flags >= 0) fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
    health_.state = BusState::kActive;
  }
}

SlcanTransport::~SlcanTransport() { Close(); }

Status SlcanTransport::Open(const std::string& device, uint32_t bitrate, SlcanOptions options) {
  Close();
  options_ = options;
  // Validate the bitrate before touching the device.
  std::vector<std::string> seq;
  INTENTNAV_RETURN_IF_ERROR(OpenSequence(bitrate, &seq));
  int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    return Status(errno == ENOENT ? StatusCode::kInvalidArgument : StatusCode::kIo,
                  Errno("slcan: cannot open '" + device + "'"));
  }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    Status st(StatusCode::kIo, Errno("slcan: '" + device + "' is not a serial device"));
    ::close(fd);
    return st;
  }
  cfmakeraw(&tio);  // no echo, no CR/LF translation: the protocol is CR-terminated bytes
  // The baud rate is irrelevant for USB CDC adapters but matters for real UART ones.
  cfsetispeed(&tio, B115200);
  cfsetospeed(&tio, B115200);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    Status st(StatusCode::kIo, Errno("slcan: cannot set raw mode on '" + device + "'"));
    ::close(fd);
    return st;
  }
  tcflush(fd, TCIOFLUSH);  // drop stale bytes from a previous session
  fd_ = fd;
  health_ = BusHealth{};
  health_.state = BusState::kActive;
  Status st = Start(bitrate);
  if (!st.ok()) {
    ::close(fd_);
    fd_ = -1;
    health_.state = BusState::kClosed;
  }
  return st;
}

Status SlcanTransport::Start(uint32_t bitrate) {
  if (fd_ < 0) return Status(StatusCode::kNotReady, "slcan transport not open");
  std::vector<std::string> seq;
  INTENTNAV_RETURN_IF_ERROR(OpenSequence(bitrate, &seq));
  decoder_.Reset();
  for (std::size_t i = 0; i < seq.size(); ++i) {
    Status st = Command(seq[i]);
    // "C" on a channel that is already closed gets BEL from many firmwares: harmless.
    if (!st.ok() && !(i == 0 && st.code() == StatusCode::kIo)) return st;
  }
  health_.state = BusState::kActive;
  return Status::Ok();
}

Status SlcanTransport::WriteAll(const std::string& bytes, bool count_drop) {
  std::size_t off = 0;
  int sleep_ms = 1;
  int retries = 0;
  while (off < bytes.size()) {
    ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
    if (n > 0) {
      off += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      health_.last_error = Errno("slcan write");
      return Status(StatusCode::kIo, health_.last_error);
    }
    // Device buffer full: back off (bounded, doubling), never spin.
    // If part of a frame already went out, the device sees a truncated line; the next CR
    // ends it, the device answers BEL and resyncs, so the stream recovers by itself.
    if (retries++ >= options_.send_retries) {
      if (count_drop) ++health_.tx_dropped;
      health_.last_error = "slcan write buffer full";
      return Status(StatusCode::kBufferTooSmall, "slcan device not accepting data after " +
                                                     std::to_string(retries - 1) + " retries");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    sleep_ms *= 2;
  }
  return Status::Ok();
}

Status SlcanTransport::Command(const std::string& command) {
  acks_ = 0;
  device_errors_ = 0;
  INTENTNAV_RETURN_IF_ERROR(WriteAll(command, false));
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.reply_timeout_ms);
  while (acks_ == 0 && device_errors_ == 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      return Status(StatusCode::kTimeout, "slcan device did not answer '" + Printable(command) +
                                              "' within " +
                                              std::to_string(options_.reply_timeout_ms) + " ms");
    }
    pollfd p{fd_, POLLIN, 0};
    int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno != EINTR) return Status(StatusCode::kIo, Errno("slcan poll"));
    if (r > 0) INTENTNAV_RETURN_IF_ERROR(ReadAvailable());
  }
  if (device_errors_ > 0) {
    return Status(StatusCode::kIo, "slcan device refused '" + Printable(command) + "'");
  }
  return Status::Ok();
}

Status SlcanTransport::ReadAvailable() {
  char buf[512];
  for (;;) {
    ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (n < 0) {
      // A pty master that went away reads EIO: the adapter was unplugged.
      health_.last_error = Errno("slcan read");
      return Status(StatusCode::kIo, health_.last_error);
    }
    if (n == 0) break;
    events_.clear();
    decoder_.Feed(buf, static_cast<std::size_t>(n), &events_);
    const double now = NowSeconds();
    for (SlcanEvent& e : events_) {
      switch (e.kind) {
        case SlcanEvent::Kind::kFrame:
          if (pending_.size() < kMaxPending) {
            e.frame.stamp = now;
            pending_.push_back(e.frame);
          } else {
            health_.last_error = "slcan receive backlog full; frame dropped";
          }
          break;
        case SlcanEvent::Kind::kAck:
          ++acks_;
          break;
        case SlcanEvent::Kind::kDeviceError:
          ++device_errors_;
          ++health_.error_frames;
          health_.last_error = e.error;
          break;
        case SlcanEvent::Kind::kMalformed:
          ++health_.error_frames;
          health_.last_error = e.error;
          break;
      }
    }
    if (static_cast<std::size_t>(n) < sizeof buf) break;
  }
  return Status::Ok();
}

Status SlcanTransport::Send(const CanFrame& frame) {
  if (!IsValid(frame)) {
    return Status(StatusCode::kInvalidArgument, "invalid CAN frame: " + ToString(frame));
  }
  if (fd_ < 0) return Status(StatusCode::kNotReady, "slcan transport not open");
  INTENTNAV_RETURN_IF_ERROR(WriteAll(EncodeFrame(frame), true));
  ++health_.tx_frames;
  return Status::Ok();
}

Status SlcanTransport::Receive(std::vector<CanFrame>* frames, std::size_t max_frames) {
  if (frames == nullptr) return Status(StatusCode::kNullArgument, "frames is null");
  if (fd_ < 0) return Status(StatusCode::kNotReady, "slcan transport not open");
  Status st = ReadAvailable();
  const std::size_t n = std::min(max_frames, pending_.size());
  frames->insert(frames->end(), pending_.begin(), pending_.begin() + static_cast<long>(n));
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(n));
  health_.rx_frames += n;
  return st;
}

void SlcanTransport::Close() {
  if (fd_ < 0) return;
  // Best effort: close the CAN channel so the adapter stops acknowledging on the bus.
  (void)WriteAll(CloseCommand(), false);
  ::close(fd_);
  fd_ = -1;
  pending_.clear();
  decoder_.Reset();
  health_.state = BusState::kClosed;
}

}  // namespace intentnav::can
