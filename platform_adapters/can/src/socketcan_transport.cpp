#include "intentnav/can/socketcan_transport.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <thread>

namespace intentnav::can {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Status ToKernelFrame(const CanFrame& f, struct can_frame* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "out is null");
  if (!IsValid(f)) return Status(StatusCode::kInvalidArgument, "invalid CAN frame: " + ToString(f));
  std::memset(out, 0, sizeof *out);
  out->can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.remote) out->can_id |= CAN_RTR_FLAG;
  out->can_dlc = f.dlc;
  if (!f.remote) std::memcpy(out->data, f.data.data(), f.dlc);
  return Status::Ok();
}

Status FromKernelFrame(const struct can_frame& in, CanFrame* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "out is null");
  if (in.can_id & CAN_ERR_FLAG) {
    return Status(StatusCode::kInvalidArgument, "error frame is not a data frame");
  }
  if (in.can_dlc > 8) {
    return Status(StatusCode::kInvalidArgument,
                  "kernel frame DLC " + std::to_string(in.can_dlc) + " > 8");
  }
  CanFrame f;
  f.extended = (in.can_id & CAN_EFF_FLAG) != 0;
  f.remote = (in.can_id & CAN_RTR_FLAG) != 0;
  f.id = in.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.dlc = in.can_dlc;
  if (!f.remote) std::memcpy(f.data.data(), in.data, f.dlc);
  *out = f;
  return Status::Ok();
}

void ToKernelFilter(const CanFilter& filter, uint32_t* can_id, uint32_t* can_mask) {
  const uint32_t id_mask = filter.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  *can_id = (filter.id & id_mask) | (filter.extended ? CAN_EFF_FLAG : 0u);
  *can_mask = (filter.mask & id_mask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
}

void ApplyErrorFrame(const struct can_frame& frame, BusHealth* health) {
  if (health == nullptr || (frame.can_id & CAN_ERR_FLAG) == 0) return;
  ++health->error_frames;
  const uint32_t cls = frame.can_id & CAN_ERR_MASK;
  std::string what;
  auto add = [&what](const char* s) {
    if (!what.empty()) what += ", ";
    what += s;
  };
  if (cls & CAN_ERR_TX_TIMEOUT) add("tx timeout");
  if (cls & CAN_ERR_LOSTARB) add("lost arbitration");
  if (cls & CAN_ERR_CRTL) {
    const uint8_t c = frame.can_dlc > 1 ? frame.data[1] : 0;
    // Most severe first: passive beats warning when a controller reports both.
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      health->state = BusState::kPassive;
      add("controller error-passive");
    } else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      health->state = BusState::kWarning;
      add("controller error-warning");
    } else if (c & CAN_ERR_CRTL_ACTIVE) {
      health->state = BusState::kActive;
      add("controller back to error-active");
    } else if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) {
      add("controller buffer overflow");
    } else {
      add("controller problem");
    }
  }
  if (cls & CAN_ERR_PROT) add("protocol violation");
  if (cls & CAN_ERR_TRX) add("transceiver error");
  if (cls & CAN_ERR_ACK) add("no ACK (no other node on the bus?)");
  if (cls & CAN_ERR_BUSERROR) add("bus error");
  if (cls & CAN_ERR_BUSOFF) {
    health->state = BusState::kBusOff;
    add("bus-off");
  }
  if (cls & CAN_ERR_RESTARTED) {
    // Restart after bus-off: the controller is error-active again.
    health->state = BusState::kActive;
    ++health->restarts;
    add("controller restarted");
  }
  health->last_error = what.empty() ? "CAN error frame" : "CAN error: " + what;
}

SocketCanTransport::~SocketCanTransport() { Close(); }

Status SocketCanTransport::Open(const std::string& interface, SocketCanOptions options) {
  Close();
  options_ = std::move(options);
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return Status(StatusCode::kInvalidArgument, "invalid CAN interface name '" + interface + "'");
  }
  int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) {
      return Status(StatusCode::kNotReady,
                    Errno("socketcan: kernel has no CAN support (load the can and can_raw "
                          "modules, or use slcan/loopback)"));
    }
    return Status(StatusCode::kIo, Errno("socketcan: socket(PF_CAN)"));
  }
  auto fail = [fd](StatusCode code, const std::string& msg) {
    ::close(fd);
    return Status(code, msg);
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    return fail(errno == ENODEV ? StatusCode::kInvalidArgument : StatusCode::kIo,
                Errno("socketcan: unknown CAN interface '" + interface + "'"));
  }
  if (!options_.filters.empty()) {
    std::vector<can_filter> kf(options_.filters.size());
    for (std::size_t i = 0; i < kf.size(); ++i) {
      ToKernelFilter(options_.filters[i], &kf[i].can_id, &kf[i].can_mask);
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(),
                     static_cast<socklen_t>(kf.size() * sizeof(can_filter))) < 0) {
      return fail(StatusCode::kIo, Errno("socketcan: CAN_RAW_FILTER"));
    }
  }
  can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                            CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
    return fail(StatusCode::kIo, Errno("socketcan: CAN_RAW_ERR_FILTER"));
  }
  int own = options_.receive_own ? 1 : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0) {
    return fail(StatusCode::kIo, Errno("socketcan: CAN_RAW_RECV_OWN_MSGS"));
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    return fail(StatusCode::kIo, Errno("socketcan: bind to '" + interface + "'"));
  }
  fd_ = fd;
  interface_ = interface;
  health_ = BusHealth{};
  health_.state = BusState::kActive;
  return Status::Ok();
}

Status SocketCanTransport::Send(const CanFrame& frame) {
  can_frame kf{};  // local copy: write() completes synchronously from it
  INTENTNAV_RETURN_IF_ERROR(ToKernelFrame(frame, &kf));
  if (fd_ < 0) return Status(StatusCode::kNotReady, "socketcan transport not open");
  if (health_.state == BusState::kBusOff) {
    return Status(StatusCode::kNotReady, "socketcan '" + interface_ + "' is bus-off");
  }
  int sleep_ms = 1;
  for (int attempt = 0;; ++attempt) {
    ssize_t n = ::write(fd_, &kf, sizeof kf);
    if (n == static_cast<ssize_t>(sizeof kf)) {
      ++health_.tx_frames;
      return Status::Ok();
    }
    if (n < 0 && errno == EINTR) continue;
    const bool full = n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK);
    if (!full) {
      health_.last_error = n < 0 ? Errno("socketcan write") : "socketcan short write";
      return Status(StatusCode::kIo, health_.last_error);
    }
    // Queue full: back off with doubling sleeps, never spin.
    if (attempt >= options_.send_retries) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    sleep_ms *= 2;
  }
  ++health_.tx_dropped;
  health_.last_error = "socketcan transmit queue full (ENOBUFS)";
  return Status(StatusCode::kBufferTooSmall,
                "socketcan '" + interface_ + "' transmit queue stayed full after back-off");
}

Status SocketCanTransport::Receive(std::vector<CanFrame>* frames, std::size_t max_frames) {
  if (frames == nullptr) return Status(StatusCode::kNullArgument, "frames is null");
  if (fd_ < 0) return Status(StatusCode::kNotReady, "socketcan transport not open");
  std::size_t got = 0;
  while (got < max_frames) {
    can_frame kf{};
    ssize_t n = ::read(fd_, &kf, sizeof kf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (n < 0) {
      health_.last_error = Errno("socketcan read");
      return Status(StatusCode::kIo, health_.last_error);
    }
    if (n != static_cast<ssize_t>(sizeof kf)) continue;  // CAN FD or truncated: not ours
    if (kf.can_id & CAN_ERR_FLAG) {
      ApplyErrorFrame(kf, &health_);
      continue;
    }
    CanFrame f;
    if (!FromKernelFrame(kf, &f).ok()) continue;
    f.stamp = NowSeconds();
    frames->push_back(f);
    ++got;
    ++health_.rx_frames;
  }
  return Status::Ok();
}

void SocketCanTransport::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  health_.state = BusState::kClosed;
}

}  // namespace intentnav::can
