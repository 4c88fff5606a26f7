#include "intentnav/can/slcan_codec.h"

namespace intentnav::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;  // tolerate lowercase from lax firmware
  return -1;
}

void AppendHex(std::string* s, uint32_t v, int digits) {
  for (int i = digits - 1; i >= 0; --i) s->push_back(kHex[(v >> (4 * i)) & 0xF]);
}

// Parses `digits` hex characters at `pos`; false on a non-hex character.
bool ParseHex(const std::string& s, std::size_t pos, int digits, uint32_t* out) {
  uint32_t v = 0;
  for (int i = 0; i < digits; ++i) {
    int h = HexValue(s[pos + static_cast<std::size_t>(i)]);
    if (h < 0) return false;
    v = (v << 4) | static_cast<uint32_t>(h);
  }
  *out = v;
  return true;
}

Status Malformed(const std::string& why, const std::string& line) {
  return Status(StatusCode::kInvalidArgument, "slcan: " + why + " in line '" + line + "'");
}

}  // namespace

std::string EncodeFrame(const CanFrame& f) {
  if (!IsValid(f)) return std::string();
  std::string s;
  s.reserve(1 + 8 + 1 + 16 + 1);
  if (f.extended) {
    s.push_back(f.remote ? 'R' : 'T');
    AppendHex(&s, f.id, 8);
  } else {
    s.push_back(f.remote ? 'r' : 't');
    AppendHex(&s, f.id, 3);
  }
  s.push_back(static_cast<char>('0' + f.dlc));
  if (!f.remote) {
    for (uint8_t i = 0; i < f.dlc; ++i) AppendHex(&s, f.data[i], 2);
  }
  s.push_back('\r');
  return s;
}

Status BitrateCommand(uint32_t bitrate, std::string* command) {
  if (command == nullptr) return Status(StatusCode::kNullArgument, "command is null");
  // Lawicel S0..S8. S7 is 800k in the Lawicel manual but 750k in python-can and the CANable
  // firmware: both rates select S7, and the adapter runs at whichever its firmware means.
  static constexpr struct {
    uint32_t rate;
    char code;
  } kRates[] = {{10000, '0'},  {20000, '1'},  {50000, '2'},  {100000, '3'}, {125000, '4'},
                {250000, '5'}, {500000, '6'}, {750000, '7'}, {800000, '7'}, {1000000, '8'}};
  for (const auto& r : kRates) {
    if (r.rate == bitrate) {
      *command = std::string("S") + r.code + "\r";
      return Status::Ok();
    }
  }
  return Status(StatusCode::kInvalidArgument,
                "slcan has no bitrate code for " + std::to_string(bitrate) +
                    " bit/s (supported: 10k 20k 50k 100k 125k 250k 500k 750k/800k 1M)");
}

Status OpenSequence(uint32_t bitrate, std::vector<std::string>* commands) {
  if (commands == nullptr) return Status(StatusCode::kNullArgument, "commands is null");
  std::string s;
  INTENTNAV_RETURN_IF_ERROR(BitrateCommand(bitrate, &s));
  *commands = {CloseCommand(), s, "O\r"};
  return Status::Ok();
}

Status DecodeLine(const std::string& line, CanFrame* frame) {
  if (frame == nullptr) return Status(StatusCode::kNullArgument, "frame is null");
  if (line.empty()) return Malformed("empty line", line);
  CanFrame f;
  const char type = line[0];
  switch (type) {
    case 't':
      f.extended = false;
      f.remote = false;
      break;
    case 'T':
      f.extended = true;
      f.remote = false;
      break;
    case 'r':
      f.extended = false;
      f.remote = true;
      break;
    case 'R':
      f.extended = true;
      f.remote = true;
      break;
    default:
      return Malformed(std::string("bad frame type character '") + type + "'", line);
  }
  const int id_digits = f.extended ? 8 : 3;
  const std::size_t dlc_pos = 1 + static_cast<std::size_t>(id_digits);
  if (line.size() < dlc_pos + 1) return Malformed("line too short for id and DLC", line);
  uint32_t id = 0;
  if (!ParseHex(line, 1, id_digits, &id)) return Malformed("bad hex in identifier", line);
  if (id > (f.extended ? kExtendedIdMask : kStandardIdMask)) {
    return Malformed("identifier out of range", line);
  }
  f.id = id;
  const char dlc_char = line[dlc_pos];
  if (dlc_char < '0' || dlc_char > '9') return Malformed("bad DLC character", line);
  if (dlc_char > '8') return Malformed("DLC > 8", line);
  f.dlc = static_cast<uint8_t>(dlc_char - '0');
  const std::size_t data_chars = f.remote ? 0 : 2u * f.dlc;
  const std::size_t expected = dlc_pos + 1 + data_chars;
  // Exact length, or exactly 4 more for the optional timestamp (Z1 mode), in ms.
  if (line.size() != expected && line.size() != expected + 4) {
    return Malformed("length mismatch (expected " + std::to_string(expected) + " or " +
                         std::to_string(expected + 4) + " characters, got " +
                         std::to_string(line.size()) + ")",
                     line);
  }
  for (uint8_t i = 0; i < f.dlc && !f.remote; ++i) {
    uint32_t byte = 0;
    if (!ParseHex(line, dlc_pos + 1 + 2u * i, 2, &byte)) return Malformed("bad hex in data", line);
    f.data[i] = static_cast<uint8_t>(byte);
  }
  if (line.size() == expected + 4) {
    uint32_t stamp = 0;
    if (!ParseHex(line, expected, 4, &stamp)) return Malformed("bad hex in timestamp", line);
  }
  *frame = f;
  return Status::Ok();
}

void SlcanDecoder::Feed(const char* data, std::size_t size, std::vector<SlcanEvent>* events) {
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (c == '\r') {
      FinishLine(events);
    } else if (c == '\a') {
      // BEL is the device's error reply; it ends whatever partial line came before it.
      if (!line_.empty() || overflow_) FinishLine(events);
      SlcanEvent e;
      e.kind = SlcanEvent::Kind::kDeviceError;
      e.error = "slcan device replied BEL (error)";
      events->push_back(std::move(e));
    } else if (c == '\n') {
      // Some adapters send CR LF; LF alone carries no meaning.
    } else if (line_.size() < kMaxLine) {
      line_.push_back(c);
    } else {
      overflow_ = true;  // keep dropping until CR resyncs
    }
  }
}

void SlcanDecoder::FinishLine(std::vector<SlcanEvent>* events) {
  SlcanEvent e;
  if (overflow_) {
    e.kind = SlcanEvent::Kind::kMalformed;
    e.error = "slcan: line longer than " + std::to_string(kMaxLine) + " characters";
  } else if (line_.empty()) {
    e.kind = SlcanEvent::Kind::kAck;
  } else {
    const char t = line_[0];
    if (t == 't' || t == 'T' || t == 'r' || t == 'R') {
      Status st = DecodeLine(line_, &e.frame);
      if (st.ok()) {
        e.kind = SlcanEvent::Kind::kFrame;
      } else {
        e.kind = SlcanEvent::Kind::kMalformed;
        e.error = st.message();
      }
    } else if (t == 'z' || t == 'Z') {
      e.kind = SlcanEvent::Kind::kAck;  // transmit acknowledgement ("z\r" / "Z\r")
    } else {
      // Anything else from the device is not a valid frame line.
      Status st = DecodeLine(line_, &e.frame);
      e.kind = SlcanEvent::Kind::kMalformed;
      e.error = st.message();
    }
  }
  events->push_back(std::move(e));
  line_.clear();
  overflow_ = false;
}

}  // namespace intentnav::can
