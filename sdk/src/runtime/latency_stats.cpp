#include "intentnav/runtime/latency_stats.h"

#include <algorithm>
#include <cmath>

namespace intentnav::runtime {

const char* LatencyModuleName(LatencyModule module) {
  switch (module) {
    case LatencyModule::kMapUpdate:
      return "map update";
    case LatencyModule::kFrontiers:
      return "frontier extraction";
    case LatencyModule::kRender:
      return "BEV render";
    case LatencyModule::kSelection:
      return "selection";
    case LatencyModule::kCycle:
      return "decision cycle";
    case LatencyModule::kSelectorEncode:
      return "selector request encoding";
    case LatencyModule::kSelectorTransport:
      return "selector network and server";
    case LatencyModule::kSelectorParse:
      return "selector answer parsing";
    case LatencyModule::kCount:
      break;
  }
  return "unknown";
}

void LatencyStats::Add(LatencyModule module, double ms) {
  const int i = static_cast<int>(module);
  if (i < 0 || i >= static_cast<int>(LatencyModule::kCount) || !std::isfinite(ms)) return;
  Acc& a = acc_[static_cast<std::size_t>(i)];
  ++a.n;
  const double d = ms - a.mean;
  a.mean += d / static_cast<double>(a.n);
  a.m2 += d * (ms - a.mean);
  a.max = std::max(a.max, ms);
  if (a.samples.size() < kReservoir) {
    a.samples.push_back(ms);
  } else {
    a.samples[(a.n - 1) % kReservoir] = ms;  // bounded memory; recent samples win
  }
}

LatencyReport LatencyStats::Report() const {
  LatencyReport r;
  for (std::size_t i = 0; i < acc_.size(); ++i) {
    const Acc& a = acc_[i];
    LatencySummary& s = r.modules[i];
    s.count = a.n;
    s.mean_ms = a.mean;
    s.std_ms = a.n > 1 ? std::sqrt(a.m2 / static_cast<double>(a.n - 1)) : 0.0;
    s.max_ms = a.max;
    if (!a.samples.empty()) {
      std::vector<double> v = a.samples;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      s.median_ms = v[v.size() / 2];
    }
  }
  return r;
}

void LatencyStats::Reset() { acc_ = {}; }

}  // namespace intentnav::runtime
