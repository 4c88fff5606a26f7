// intentnav-sim episodes: an ObjectNav episode dataset of a split.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim::tools {

int EpisodesCommand(const std::string& split, int houses, int per_house, const std::string& out) {
  uint32_t begin = 0, end = 0;
  const Status range = SplitSeeds(split, &begin, &end);
  if (!range.ok()) return Fail(range);
  if (houses > 0) end = std::min<uint32_t>(end, begin + static_cast<uint32_t>(houses));
  std::vector<Episode> all;
  for (uint32_t seed = begin; seed < end; ++seed) {
    const House house = GenerateHouse(seed);
    std::vector<Episode> eps;
    if (const Status s = GenerateEpisodes(house, per_house, 0, EpisodeOptions{}, &eps); !s.ok())
      return Fail(s);
    all.insert(all.end(), eps.begin(), eps.end());
    if ((seed - begin + 1) % 10 == 0 || seed + 1 == end) {
      std::printf("  [%3u%%] house %u / %u, %zu episodes\n",
                  100 * (seed - begin + 1) / (end - begin), seed - begin + 1, end - begin,
                  all.size());
      std::fflush(stdout);
    }
  }
  if (const Status s = SaveEpisodes(out, all); !s.ok()) return Fail(s);
  std::printf("wrote %zu %s episodes to %s\n", all.size(), split.c_str(), out.c_str());
  return 0;
}

}  // namespace intentnav::sim::tools
