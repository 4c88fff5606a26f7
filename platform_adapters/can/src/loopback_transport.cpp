#include "intentnav/can/loopback_transport.h"

#include <algorithm>

namespace intentnav::can {

LoopbackBus::LoopbackBus(std::size_t queue_capacity)
    : capacity_(std::max<std::size_t>(queue_capacity, 1)) {}

LoopbackBus::~LoopbackBus() {
  // Endpoints that outlive the bus become closed instead of dangling.
  std::lock_guard<std::mutex> lock(mu_);
  for (LoopbackTransport* e : endpoints_) {
    e->bus_ = nullptr;
    e->health_.state = BusState::kClosed;
  }
  endpoints_.clear();
}

std::unique_ptr<FrameTransport> LoopbackBus::Connect() {
  std::unique_ptr<LoopbackTransport> e(new LoopbackTransport(this));
  std::lock_guard<std::mutex> lock(mu_);
  e->health_.state = bus_off_ ? BusState::kBusOff : BusState::kActive;
  endpoints_.push_back(e.get());
  return e;
}

void LoopbackBus::SetBusOff(bool bus_off) {
  std::lock_guard<std::mutex> lock(mu_);
  if (bus_off == bus_off_) return;
  bus_off_ = bus_off;
  for (LoopbackTransport* e : endpoints_) {
    e->health_.state = bus_off ? BusState::kBusOff : BusState::kActive;
    if (bus_off) {
      ++e->health_.error_frames;
      e->health_.last_error = "bus-off";
    } else {
      ++e->health_.restarts;  // recovery from bus-off, as a controller restart reports it
    }
  }
}

bool LoopbackBus::bus_off() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bus_off_;
}

Status LoopbackBus::Deliver(LoopbackTransport* sender, const CanFrame& frame) {
  std::lock_guard<std::mutex> lock(mu_);
  if (sender->bus_ == nullptr) return Status(StatusCode::kNotReady, "loopback endpoint closed");
  if (bus_off_) return Status(StatusCode::kNotReady, "loopback bus is bus-off");
  // Reject before delivering anywhere so a frame is either on the bus for all or for none.
  for (LoopbackTransport* e : endpoints_) {
    if (e != sender && e->queue_.size() >= capacity_) {
      ++sender->health_.tx_dropped;
      return Status(StatusCode::kBufferTooSmall,
                    "loopback receive queue full (" + std::to_string(capacity_) + " frames)");
    }
  }
  for (LoopbackTransport* e : endpoints_) {
    if (e == sender) continue;
    e->queue_.push_back(frame);  // copy: the caller's frame may be on its stack
  }
  ++sender->health_.tx_frames;
  return Status::Ok();
}

void LoopbackBus::Detach(LoopbackTransport* endpoint) {
  std::lock_guard<std::mutex> lock(mu_);
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), endpoint), endpoints_.end());
  endpoint->bus_ = nullptr;
  endpoint->queue_.clear();
  endpoint->health_.state = BusState::kClosed;
}

LoopbackTransport::LoopbackTransport(LoopbackBus* bus) : bus_(bus) {}

LoopbackTransport::~LoopbackTransport() { Close(); }

Status LoopbackTransport::Send(const CanFrame& frame) {
  if (!IsValid(frame)) {
    return Status(StatusCode::kInvalidArgument, "invalid CAN frame: " + ToString(frame));
  }
  // bus_ is only cleared under the bus mutex; reading it here races only with Close() on
  // this same endpoint, which the caller owns.
  LoopbackBus* bus = bus_;
  if (bus == nullptr) return Status(StatusCode::kNotReady, "loopback endpoint closed");
  return bus->Deliver(this, frame);
}

Status LoopbackTransport::Receive(std::vector<CanFrame>* frames, std::size_t max_frames) {
  if (frames == nullptr) return Status(StatusCode::kNullArgument, "frames is null");
  LoopbackBus* bus = bus_;
  if (bus == nullptr) return Status(StatusCode::kNotReady, "loopback endpoint closed");
  std::lock_guard<std::mutex> lock(bus->mu_);
  std::size_t n = 0;
  while (n < max_frames && !queue_.empty()) {
    frames->push_back(queue_.front());
    queue_.pop_front();
    ++n;
  }
  health_.rx_frames += n;
  return Status::Ok();
}

BusHealth LoopbackTransport::Health() const {
  LoopbackBus* bus = bus_;
  if (bus == nullptr) return health_;
  std::lock_guard<std::mutex> lock(bus->mu_);
  return health_;
}

void LoopbackTransport::Close() {
  if (bus_ != nullptr) bus_->Detach(this);
}

}  // namespace intentnav::can
