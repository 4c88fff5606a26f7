// In-process CAN bus for tests and simulated peers: every endpoint Connect() hands out sees
// the frames the other endpoints send (never its own), like a real bus with loopback off.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "intentnav/can/frame_transport.h"

namespace intentnav::can {

class LoopbackTransport;

class LoopbackBus {
 public:
  // queue_capacity: frames each endpoint holds before further frames to it are dropped.
  explicit LoopbackBus(std::size_t queue_capacity = 1024);
  ~LoopbackBus();
  LoopbackBus(const LoopbackBus&) = delete;
  LoopbackBus& operator=(const LoopbackBus&) = delete;

  // A new endpoint on this bus; the bus must outlive its endpoints.
  std::unique_ptr<FrameTransport> Connect();

  // Simulates bus-off (Send fails with kNotReady); clearing it counts one restart.
  void SetBusOff(bool bus_off);
  bool bus_off() const;
  std::size_t queue_capacity() const { return capacity_; }

 private:
  friend class LoopbackTransport;
  Status Deliver(LoopbackTransport* sender, const CanFrame& frame);
  void Detach(LoopbackTransport* endpoint);

  const std::size_t capacity_;
  mutable std::mutex mu_;  // guards everything below and every endpoint's queue/health
  std::vector<LoopbackTransport*> endpoints_;
  bool bus_off_ = false;
};

class LoopbackTransport : public FrameTransport {
 public:
  ~LoopbackTransport() override;
  const char* name() const override { return "loopback"; }
  Status Send(const CanFrame& frame) override;
  Status Receive(std::vector<CanFrame>* frames, std::size_t max_frames = 256) override;
  BusHealth Health() const override;
  void Close() override;

 private:
  friend class LoopbackBus;
  explicit LoopbackTransport(LoopbackBus* bus);

  LoopbackBus* bus_;  // null after Close()
  std::deque<CanFrame> queue_;
  BusHealth health_;
};

}  // namespace intentnav::can
