// Shared helpers for the DDS adapter tests: per-test loopback domains, polling waits, raw
// CDR capture from a reader and a by-hand XCDR1 encoder to compare against.
#pragma once

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "intentnav/dds/domain_options.h"

namespace intentnav::dds::test {

// One domain id per test (100 + n) so parallel ctest processes never discover each other,
// and a discovery tag per process tree so concurrent runs of the suite (say a release and
// a sanitizer build on one CI host) stay apart too. A spawned peer inherits the tag.
inline std::string TestTag() {
  const char* inherited = std::getenv("INTENTNAV_DDS_TEST_TAG");
  if (inherited != nullptr) return inherited;
  static const std::string tag = "intentnav-test-" + std::to_string(getpid());
  setenv("INTENTNAV_DDS_TEST_TAG", tag.c_str(), 1);
  return tag;
}

inline DomainOptions TestDomain(uint32_t n) {
  DomainOptions o = DomainOptions::Loopback(100 + n);
  o.discovery_tag = TestTag();
  return o;
}

// Polls `done` every millisecond until it holds or `timeout_s` of real time passed.
inline bool WaitUntil(const std::function<bool()>& done, double timeout_s = 2.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// Takes one sample as its serialized bytes (encapsulation header included).
inline bool TakeRawSample(dds_entity_t reader, std::vector<uint8_t>* bytes) {
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (dds_takecdr(reader, &sd, 1, &info, 0) != 1 || sd == nullptr) return false;
  const uint32_t size = ddsi_serdata_size(sd);
  bytes->assign(size, 0);
  ddsi_serdata_to_ser(sd, 0, size, bytes->data());
  ddsi_serdata_unref(sd);
  return true;
}

// XCDR1 little endian, as written by hand from the rules: 4-byte encapsulation header
// {0x00, 0x01 (CDR_LE), options}, primitives aligned to their size relative to the
// byte after the header, strings as uint32 length including the NUL, then the bytes.
class CdrLe {
 public:
  CdrLe() : buf_{0x00, 0x01, 0x00, 0x00} {}
  CdrLe& I32(int32_t v) { return Prim(&v, 4); }
  CdrLe& U32(uint32_t v) { return Prim(&v, 4); }
  CdrLe& I64(int64_t v) { return Prim(&v, 8); }
  CdrLe& F64(double v) { return Prim(&v, 8); }
  CdrLe& Bool(bool v) {
    buf_.push_back(v ? 1 : 0);
    return *this;
  }
  CdrLe& Str(const std::string& s) {
    U32(static_cast<uint32_t>(s.size() + 1));
    buf_.insert(buf_.end(), s.begin(), s.end());
    buf_.push_back(0);
    return *this;
  }
  CdrLe& Bytes(const std::vector<uint8_t>& b) {
    U32(static_cast<uint32_t>(b.size()));
    buf_.insert(buf_.end(), b.begin(), b.end());
    return *this;
  }
  // Cyclone pads the payload to a multiple of 4 and records the pad count in the low bits
  // of the options field (as DDS-XTypes 7.6.3.1.2 describes).
  std::vector<uint8_t> Finish() const {
    std::vector<uint8_t> out = buf_;
    const std::size_t pad = (4 - (out.size() - 4) % 4) % 4;
    out.insert(out.end(), pad, 0);
    out[3] = static_cast<uint8_t>(pad);
    return out;
  }
  std::size_t payload_size() const { return buf_.size() - 4; }

 private:
  CdrLe& Prim(const void* v, std::size_t n) {
    while ((buf_.size() - 4) % n != 0) buf_.push_back(0);
    const auto* p = static_cast<const uint8_t*>(v);
    buf_.insert(buf_.end(), p, p + n);  // x86-64 and aarch64 are little endian
    return *this;
  }
  std::vector<uint8_t> buf_;
};

inline std::string Hex(const std::vector<uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i > 0) s += (i % 16 == 0) ? '\n' : ' ';
    s += d[b[i] >> 4];
    s += d[b[i] & 15];
  }
  return s;
}

}  // namespace intentnav::dds::test
