// The Habitat-Web reference_replay demo loader (sim::LoadReferenceReplay), on the fuzz bytes
// as a file (the loader takes a path). Both conventions are reached: files with the SDK's
// "frame" key (z up) and Habitat-Web's own (y up, [x, y, z, w]). Property: a demo set that
// loads with finite values survives SaveReferenceReplay -> LoadReferenceReplay unchanged in
// shape (episodes, steps, actions).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "intentnav/sim/episodes/episode_runner.h"

namespace sim = intentnav::sim;

namespace {

std::string TempPath(const char* tag) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/intentnav_fuzz_replay_" +
         std::to_string(getpid()) + "_" + tag + ".json";
}

bool WriteFile(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

bool AllFinite(const std::vector<sim::RecordedEpisode>& eps) {
  for (const auto& e : eps) {
    for (const auto& s : e.steps) {
      if (!std::isfinite(s.state.position.x()) || !std::isfinite(s.state.position.y()) ||
          !std::isfinite(s.state.yaw)) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 65536) return 0;
  static const std::string in_path = TempPath("in");
  static const std::string out_path = TempPath("out");
  if (!WriteFile(in_path, data, size)) return 0;
  std::vector<sim::RecordedEpisode> eps;
  const intentnav::Status st = sim::LoadReferenceReplay(in_path, &eps);
  if (st.ok() && AllFinite(eps)) {
    if (!sim::SaveReferenceReplay(out_path, eps).ok()) return 0;
    std::vector<sim::RecordedEpisode> back;
    const intentnav::Status st2 = sim::LoadReferenceReplay(out_path, &back);
    if (!st2.ok()) {
      std::fprintf(stderr, "saved demos do not load again: %s\n", st2.message().c_str());
      std::abort();
    }
    if (back.size() != eps.size()) std::abort();
    for (size_t i = 0; i < eps.size(); ++i) {
      if (back[i].steps.size() != eps[i].steps.size()) std::abort();
      if (back[i].episode_id != eps[i].episode_id) std::abort();
      for (size_t j = 0; j < eps[i].steps.size(); ++j) {
        if (back[i].steps[j].action != eps[i].steps[j].action) std::abort();
      }
    }
  }
  std::remove(in_path.c_str());
  std::remove(out_path.c_str());
  return 0;
}
