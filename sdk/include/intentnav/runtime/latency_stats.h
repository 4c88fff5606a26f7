// Per-module latency accumulators for the simulator's report (paper table 9): count, mean
// and standard deviation (Welford) plus a bounded reservoir for the median.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

namespace intentnav::runtime {

enum class LatencyModule : int {
  kMapUpdate = 0,  // one depth or LiDAR frame integrated
  kFrontiers = 1,  // frontier extraction + birth-frame bookkeeping
  kRender = 2,     // BEV render of a decision
  kSelection = 3,  // selector call on the worker
  kCycle = 4,      // one decision cycle on the caller's thread: candidates, field, render, prompt
  // The stages a selector module that talks to a server reports (Selector::LastTiming).
  kSelectorEncode = 5,     // building the request
  kSelectorTransport = 6,  // network and server
  kSelectorParse = 7,      // reading the answer
  kCount = 8,
};

const char* LatencyModuleName(LatencyModule module);

struct LatencySummary {
  uint64_t count = 0;
  double mean_ms = 0.0, std_ms = 0.0, median_ms = 0.0, max_ms = 0.0;
};

struct LatencyReport {
  std::array<LatencySummary, static_cast<int>(LatencyModule::kCount)> modules;
  const LatencySummary& operator[](LatencyModule m) const { return modules[static_cast<int>(m)]; }
};

// Wall milliseconds since `t0` on the monotonic clock every module's latency is measured on.
using LatencyClock = std::chrono::steady_clock;
inline double MsSince(LatencyClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(LatencyClock::now() - t0).count();
}

class LatencyStats {
 public:
  void Add(LatencyModule module, double ms);
  LatencyReport Report() const;
  void Reset();

 private:
  static constexpr std::size_t kReservoir = 4096;  // samples kept per module for the median
  struct Acc {
    uint64_t n = 0;
    double mean = 0.0, m2 = 0.0, max = 0.0;
    std::vector<double> samples;  // first kReservoir, then overwritten round robin
  };
  std::array<Acc, static_cast<int>(LatencyModule::kCount)> acc_;
};

}  // namespace intentnav::runtime
