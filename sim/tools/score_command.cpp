// intentnav-sim score: recorded trajectories scored against their episodes.
#include <map>
#include <string>
#include <vector>

#include "commands.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim::tools {

int ScoreCommand(const std::string& episodes_path, const std::string& replay_path) {
  std::vector<Episode> episodes;
  std::vector<RecordedEpisode> replays;
  if (const Status s = LoadEpisodes(episodes_path, &episodes); !s.ok()) return Fail(s);
  if (const Status s = LoadReferenceReplay(replay_path, &replays); !s.ok()) return Fail(s);
  std::map<std::string, const Episode*> by_id;
  for (const Episode& e : episodes) by_id[e.episode_id] = &e;
  std::vector<EpisodeMetrics> metrics;
  for (const RecordedEpisode& r : replays) {
    const auto it = by_id.find(r.episode_id);
    if (it == by_id.end())
      return Fail(Status(StatusCode::kInvalidArgument,
                         "episode " + r.episode_id + " is not in " + episodes_path));
    const House h = GenerateHouse(it->second->house_seed);
    WorldGrid g;
    if (const Status s = BuildWorldGrid(h.scene, h.bounds_min, h.bounds_max, AgentBody{}, &g);
        !s.ok())
      return Fail(s);
    EpisodeMetrics m;
    if (const Status s = ScoreEpisode(g, *it->second, r, &m); !s.ok()) return Fail(s);
    metrics.push_back(m);
  }
  PrintAggregate(metrics);
  return 0;
}

}  // namespace intentnav::sim::tools
