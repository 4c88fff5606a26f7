// intentnav-sim run: agents stepped through episodes (oracle or random, discrete or velocity),
// recorded and scored.
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim::tools {

int RunCommand(const std::string& episodes_path, const std::string& policy, const std::string& mode,
               int limit, const std::string& out) {
  std::vector<Episode> episodes;
  if (const Status s = LoadEpisodes(episodes_path, &episodes); !s.ok()) return Fail(s);
  if (limit > 0 && static_cast<std::size_t>(limit) < episodes.size()) episodes.resize(limit);
  std::vector<RecordedEpisode> recorded;
  std::vector<EpisodeMetrics> metrics;
  std::map<uint32_t, std::pair<House, WorldGrid>> houses;
  std::mt19937 rng(1);
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const Episode& e = episodes[i];
    auto it = houses.find(e.house_seed);
    if (it == houses.end()) {
      if (houses.size() > 8) houses.clear();  // bounded cache
      House h = GenerateHouse(e.house_seed);
      WorldGrid g;
      if (const Status s = BuildWorldGrid(h.scene, h.bounds_min, h.bounds_max, AgentBody{}, &g);
          !s.ok())
        return Fail(s);
      it = houses.emplace(e.house_seed, std::make_pair(std::move(h), std::move(g))).first;
    }
    const WorldGrid& grid = it->second.second;
    planning::GeodesicField field;
    if (const Status s = GoalField(grid, e, &field); !s.ok()) return Fail(s);
    RecordedEpisode rec;
    Status s;
    if (mode == "discrete") {
      DiscretePolicy p;
      if (policy == "oracle") {
        p = MakeOracleDiscretePolicy(grid, field);
      } else if (policy == "random") {
        // Forward until blocked, then a random turn; never STOPs (a lower bound).
        p = [&rng](const AgentState&, int32_t, bool collided) {
          if (!collided && rng() % 8 != 0) return Action::kMoveForward;
          return rng() % 2 ? Action::kTurnLeft : Action::kTurnRight;
        };
      } else {
        return Fail(Status(StatusCode::kInvalidArgument, "policy must be oracle or random"));
      }
      s = RunDiscreteEpisode(grid, e, p, &rec);
    } else if (mode == "continuous") {
      // Velocity wander for a wheeled base: 0.5 m/s ahead, turn in place when blocked.
      s = RunContinuousEpisode(
          grid, e, WheeledMecanumProfile(), 0.2, 250,
          [&rng](const AgentState&, int32_t, bool collided) {
            return collided ? Eigen::Vector3d(0, 0, rng() % 2 ? 1.2 : -1.2)
                            : Eigen::Vector3d(0.5, 0, 0.1 * (static_cast<int>(rng() % 3) - 1));
          },
          &rec);
    } else {
      return Fail(Status(StatusCode::kInvalidArgument, "mode must be discrete or continuous"));
    }
    if (!s.ok()) return Fail(s);
    EpisodeMetrics m;
    if (const Status ss = ScoreEpisode(grid, e, rec, &m); !ss.ok()) return Fail(ss);
    std::printf("  [%3zu/%zu] %-32s %-10s steps %4zu  %s  SPL %.2f  DTG %.2f\n", i + 1,
                episodes.size(), e.episode_id.c_str(), e.object_category.c_str(),
                rec.steps.size() - 1, m.success ? "success" : "failure", m.spl, m.dtg);
    recorded.push_back(std::move(rec));
    metrics.push_back(m);
  }
  PrintAggregate(metrics);
  if (!out.empty()) {
    if (const Status s = SaveReferenceReplay(out, recorded); !s.ok()) return Fail(s);
    std::printf("wrote %s (reference_replay)\n", out.c_str());
  }
  return 0;
}

}  // namespace intentnav::sim::tools
