// Lawicel slcan ASCII protocol as pure functions: frame encoding, commands, and a streaming
// decoder for what the device sends back (frames, CR acks, BEL errors), independent of I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/can/can_frame.h"
#include "intentnav/core/status.h"

namespace intentnav::can {

// "t1238112233...\r": uppercase hex, 't'/'T' data, 'r'/'R' remote (DLC, no data).
// An invalid frame (IsValid false) encodes to an empty string.
std::string EncodeFrame(const CanFrame& frame);

// "S6\r" for 500000; "S7\r" for both 750000 (python-can, CANable) and 800000 (Lawicel);
// kInvalidArgument for a bitrate slcan has no code for.
Status BitrateCommand(uint32_t bitrate, std::string* command);

// {"C\r", "S<n>\r", "O\r"}: close (in case it was left open), set bitrate, open.
Status OpenSequence(uint32_t bitrate, std::vector<std::string>* commands);

inline const char* CloseCommand() { return "C\r"; }

// Parses one line without its CR. kInvalidArgument with a specific message when malformed.
// A 4-hex-digit Lawicel timestamp suffix is accepted (and ignored) when the length says so.
Status DecodeLine(const std::string& line, CanFrame* frame);

struct SlcanEvent {
  enum class Kind { kFrame, kAck, kDeviceError, kMalformed };
  Kind kind = Kind::kFrame;
  CanFrame frame;     // kFrame
  std::string error;  // kMalformed: why the line was rejected
};

// Streaming decoder: feed arbitrary byte chunks (lines may split across reads); complete
// lines become events. A malformed line yields one kMalformed event and the decoder resyncs
// at the next CR. An empty line (bare CR) and 'z'/'Z' transmit acks are kAck; any other
// line that is not a well-formed frame is kMalformed ('bad frame type character').
class SlcanDecoder {
 public:
  // Bounded line buffer: a line longer than this without CR is dropped as malformed.
  static constexpr std::size_t kMaxLine = 64;

  void Feed(const char* data, std::size_t size, std::vector<SlcanEvent>* events);
  void Reset() {
    line_.clear();
    overflow_ = false;
  }

 private:
  void FinishLine(std::vector<SlcanEvent>* events);

  std::string line_;
  bool overflow_ = false;
};

}  // namespace intentnav::can
