// slcan (Lawicel ASCII) CAN adapter over a serial device (CANable, USBtin): raw termios,
// non-blocking I/O, the open sequence checked for CR/BEL replies, frames via slcan_codec.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/frame_transport.h"
#include "intentnav/can/slcan_codec.h"

namespace intentnav::can {

struct SlcanOptions {
  int reply_timeout_ms = 200;  // per open-sequence command
  int send_retries = 5;        // EAGAIN back-off attempts (1 ms, doubling) before dropping
};

class SlcanTransport : public FrameTransport {
 public:
  SlcanTransport() = default;
  // Takes ownership of an already-open descriptor (a tty or pty), e.g. for tests; the
  // descriptor is switched to non-blocking. Call Start() to run the open sequence, or use
  // the transport directly when the device is already open.
  SlcanTransport(int fd, SlcanOptions options);
  ~SlcanTransport() override;
  SlcanTransport(const SlcanTransport&) = delete;
  SlcanTransport& operator=(const SlcanTransport&) = delete;

  // Opens `device` (e.g. /dev/ttyACM0) in raw mode and runs the open sequence.
  Status Open(const std::string& device, uint32_t bitrate, SlcanOptions options = {});
  // Runs the open sequence on the descriptor given to the constructor.
  Status Start(uint32_t bitrate);

  const char* name() const override { return "slcan"; }
  Status Send(const CanFrame& frame) override;
  Status Receive(std::vector<CanFrame>* frames, std::size_t max_frames = 256) override;
  BusHealth Health() const override { return health_; }
  void Close() override;

 private:
  Status WriteAll(const std::string& bytes, bool count_drop);
  Status Command(const std::string& command);  // writes and waits for CR / BEL
  Status ReadAvailable();  // reads what the device sent and decodes it into pending_

  int fd_ = -1;
  SlcanOptions options_;
  SlcanDecoder decoder_;
  std::vector<SlcanEvent> events_;    // scratch, reused so Receive allocates nothing warm
  std::vector<CanFrame> pending_;     // decoded frames not yet handed out (bounded)
  int acks_ = 0, device_errors_ = 0;  // replies seen since the last Command()
  BusHealth health_;
};

}  // namespace intentnav::can
