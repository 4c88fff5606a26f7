// slcan codec: the streaming decoder fed in arbitrary chunks, DecodeLine on every line, and
// the encode/decode round trip of every frame that decodes (a property, not just "no crash").
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "intentnav/can/slcan_codec.h"

using intentnav::can::CanFrame;
using intentnav::can::DecodeLine;
using intentnav::can::EncodeFrame;
using intentnav::can::IsValid;
using intentnav::can::SlcanDecoder;
using intentnav::can::SlcanEvent;

namespace {

void CheckRoundTrip(const CanFrame& f) {
  if (!IsValid(f)) std::abort();  // the decoder produced a frame it calls invalid
  const std::string line = EncodeFrame(f);
  if (line.empty() || line.back() != '\r') std::abort();
  CanFrame g;
  if (!DecodeLine(line.substr(0, line.size() - 1), &g).ok()) std::abort();
  if (!(g == f)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;
  // First byte: chunking of the stream (1..16 bytes per Feed; 0 = all at once).
  intentnav::fuzz::FuzzInput in(data, size);
  const uint8_t chunk = in.U8() % 17;
  const std::vector<uint8_t> rest = in.Rest();
  const char* text = reinterpret_cast<const char*>(rest.data());

  SlcanDecoder decoder;
  std::vector<SlcanEvent> events;
  if (chunk == 0) {
    decoder.Feed(text, rest.size(), &events);
  } else {
    for (size_t i = 0; i < rest.size(); i += chunk) {
      const size_t n = rest.size() - i < chunk ? rest.size() - i : chunk;
      decoder.Feed(text + i, n, &events);
    }
  }
  for (const SlcanEvent& e : events) {
    if (e.kind == SlcanEvent::Kind::kFrame) CheckRoundTrip(e.frame);
    if (e.kind == SlcanEvent::Kind::kMalformed && e.error.empty()) std::abort();
  }

  // Every CR-separated piece through DecodeLine directly (no line-length bound there).
  size_t start = 0;
  for (size_t i = 0; i <= rest.size(); ++i) {
    if (i == rest.size() || rest[i] == '\r') {
      const std::string line(text + start, i - start);
      CanFrame f;
      if (DecodeLine(line, &f).ok()) CheckRoundTrip(f);
      start = i + 1;
    }
  }
  decoder.Reset();
  return 0;
}
