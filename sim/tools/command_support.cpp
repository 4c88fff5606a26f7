// What the intentnav-sim subcommands share: the error exit, the default configuration file and
// the one-line metrics summary.
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "commands.h"

namespace intentnav::sim::tools {

int Fail(const Status& s) {
  std::fprintf(stderr, "error: %s: %s\n", StatusCodeName(s.code()), s.message().c_str());
  return 1;
}

// configs/habitat_sim.yaml next to the working directory or the binary (build trees and
// installs); empty when none is found.
std::string FindDefaultConfig(const char* argv0) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates = {fs::path("configs") / "habitat_sim.yaml"};
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv0, ec);
  if (!exe.empty()) {
    const fs::path dir = exe.parent_path();
    for (const fs::path& up : {dir.parent_path().parent_path(), dir.parent_path(), dir})
      candidates.push_back(up / "configs" / "habitat_sim.yaml");
    candidates.push_back(dir.parent_path() / "share" / "intentnav" / "configs" /
                         "habitat_sim.yaml");
  }
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  }
  return {};
}

void PrintAggregate(const std::vector<EpisodeMetrics>& metrics) {
  AggregateMetrics a;
  if (!Aggregate(metrics, &a).ok()) return;
  std::printf(
      "%d episodes: SR %.1f  SPL %.1f  SoftSPL %.1f  DTG %.2f m (%d unreachable)  LSR %.3f  PMR "
      "%.3f\n",
      a.episodes, a.success_rate, a.spl, a.soft_spl, a.dtg, a.dtg_unreachable, a.lsr, a.pmr);
}

}  // namespace intentnav::sim::tools
