// Byte reader shared by the fuzz targets: fixed-width values from the front of the input,
// doubles biased towards the values that break numeric code (NaN, inf, huge, tiny,
// negative zero), and the rest of the input as a payload.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace intentnav::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t remaining() const { return size_ - pos_; }
  bool empty() const { return pos_ >= size_; }

  uint8_t U8() {
    if (pos_ >= size_) return 0;
    return data_[pos_++];
  }
  uint16_t U16() { return static_cast<uint16_t>(U8() | (U8() << 8)); }
  uint32_t U32() { return static_cast<uint32_t>(U16()) | (static_cast<uint32_t>(U16()) << 16); }
  uint64_t U64() { return static_cast<uint64_t>(U32()) | (static_cast<uint64_t>(U32()) << 32); }
  int32_t I32() { return static_cast<int32_t>(U32()); }
  bool Bool() { return (U8() & 1) != 0; }

  // A value in [lo, hi] (inclusive) from one or two bytes.
  int32_t Range(int32_t lo, int32_t hi) {
    if (hi <= lo) return lo;
    const uint32_t span = static_cast<uint32_t>(hi - lo) + 1;
    const uint32_t v = span <= 256 ? U8() : U16();
    return lo + static_cast<int32_t>(v % span);
  }

  // One selector byte: a special value, a small "sane" value around `typical`, or raw bits.
  double Double(double typical = 1.0) {
    const uint8_t k = U8();
    switch (k % 16) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -std::numeric_limits<double>::infinity();
      case 3:
        return 1e300;
      case 4:
        return -1e300;
      case 5:
        return 0.0;
      case 6:
        return -0.0;
      case 7:
        return std::numeric_limits<double>::denorm_min();
      case 8:
        return 1e7;
      case 9: {
        uint64_t bits = U64();
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
      }
      default: {
        // Small signed value: typical * (int16 / 4096).
        const int16_t v = static_cast<int16_t>(U16());
        return typical * static_cast<double>(v) / 4096.0;
      }
    }
  }

  float Float(float typical = 1.0f) { return static_cast<float>(Double(typical)); }

  // `n` bytes (fewer when the input runs out).
  std::vector<uint8_t> Bytes(size_t n) {
    const size_t k = n < remaining() ? n : remaining();
    std::vector<uint8_t> out(data_ + pos_, data_ + pos_ + k);
    pos_ += k;
    return out;
  }
  std::string String(size_t max_len) {
    const size_t n = U8() % (max_len + 1);
    const std::vector<uint8_t> b = Bytes(n);
    return std::string(b.begin(), b.end());
  }
  std::vector<uint8_t> Rest() { return Bytes(remaining()); }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace intentnav::fuzz
