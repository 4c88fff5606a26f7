// Frontier-based Human-Intent Labeling (paper section 3.2, appendix B): a demonstration's
// low-level actions are replayed through the SDK's own pipeline (mapping, frontiers, candidate
// set, BEV render, visual memory, target verification) after the 12-step panoramic start, and
// every sampled step becomes a candidate-level training sample: the exact candidate set the
// policy sees at that step, labelled by three strategies over the same candidates:
//   0  pose-heading matching: the frontier needing the smallest turn from the current heading
//   1  future-trajectory matching: the frontier whose planned path (world-grid geodesic) is
//      closest to the rest of the demonstration, by a one-sided Chamfer distance
//   2  frontier collapse (algorithm 2): advance K forward moves, then until some current
//      frontier is more than sigma_evo (geodesic) from the future frontier set; the label is
//      the frontier farthest (geodesic nearest-neighbour) from that future set; strategy 1
//      when every frontier is unreachable or the largest distance is below the collapse
//      threshold.
// A step with a verified target in the set is labelled with the target for every strategy.
// Geodesic distances run on the world's navigable grid (the simulator's truth, as Habitat's
// pathfinder is in the paper).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/core/status.h"
#include "intentnav/runtime/navigator_options.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_runner.h"

namespace intentnav::sim {

struct IntentLabelingOptions {
  int32_t forward_moves = 6;        // K: forward moves before the pivot may be taken
  double sigma_evo = 1.0;           // m: frontier-evolution threshold
  double collapse_threshold = 0.5;  // m: below it, frontier collapse falls back to strategy 1
  int32_t every = 2;                // sample every N replayed steps after the sweep
  int32_t sweep_steps = 12;         // panoramic start prepended to the replay (30 deg turns)
  int32_t max_steps = 500;          // replay filter: longer demonstrations are dropped
  double snap_radius = 0.5;         // m: frontier points sit at unknown space; snapped to the
                                    // nearest navigable cell within this radius
  int32_t field_cache = 48;         // future-frontier distance fields kept per episode
  // s the replay's recording selector sleeps per selection. 0 in use; the tests set it to
  // show that the samples do not depend on how fast the navigator's worker thread answers.
  double recorder_delay = 0.0;
};

Status ValidateIntentLabelingOptions(const IntentLabelingOptions& options);

constexpr int kNumLabelStrategies = 3;

struct LabeledSample {
  std::string episode_id;
  int32_t step = 0;  // replay step (the sweep included)
  std::string goal;
  Eigen::Vector2d agent = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  cv::Mat bev;         // the RGB 448 x 448 render the policy sees
  std::string prompt;  // appendix G, exactly as the navigator builds it
  std::vector<candidates::Candidate> candidates;
  std::vector<uint64_t> image_ids;  // per candidate; 0: no memory frame
  // Per candidate, the simulator's truth: the RoomType (as int) of the room the candidate lies
  // in, -1 outside every room. Not something the SDK knows; the corpus carries it so a policy
  // can be taught to read a room's type from what it sees (an auxiliary target).
  std::vector<int32_t> rooms;
  std::array<int32_t, kNumLabelStrategies> labels{{-1, -1, -1}};
  bool target_step = false;
  bool fallback = false;  // strategy 2 fell back to strategy 1
  // Only for demonstrations that record their intent (RecordedStep::intent, our demonstrator):
  // the waypoint followed at this step, and the frontier nearest it within
  // policy::kFollowedRadius (-1: none recorded, none that near, or a target step). Not a
  // training label: it measures how often each strategy recovers the demonstrator's intent.
  std::optional<Eigen::Vector2d> intent;
  int32_t intent_label = -1;
};

struct LabeledEpisode {
  std::string episode_id;
  std::string dropped;  // why the episode was filtered out; empty when kept
  int32_t replay_steps = 0;
  std::vector<LabeledSample> samples;
  std::map<uint64_t, cv::Mat> images;  // memory frames by id (RGB)
};

// Replays `demo` (steps[0] the dummy STOP with the start state, as recorded) in `world`.
// Episode filters (the paper's): an unsuccessful demonstration, one longer than max_steps, or
// one whose recorded states the actions do not reproduce is dropped (out->dropped says why;
// not an error). Blocked forward moves (idle frames) are removed before the replay.
Status LabelDemonstration(const RecordedEpisode& demo, const Episode& episode, HouseWorld* world,
                          const runtime::NavigatorOptions& navigator, const ClosedLoopOptions& loop,
                          const IntentLabelingOptions& options, LabeledEpisode* out);

// The three strategies on one step, exposed for tests. `positions`/`forward` describe the
// replay from this step on: positions[0] is the agent now, positions[k] after k more actions,
// forward[k] whether action k (from positions[k]) was a forward move; `future_frontiers[k]`
// is the frontier set at positions[k]. Candidates are frontiers (+ a target last).
struct LabelingStep {
  Eigen::Vector2d agent = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  std::vector<candidates::Candidate> candidates;
  std::vector<Eigen::Vector2d> positions;
  std::vector<bool> forward;
  std::vector<std::vector<Eigen::Vector2d>> future_frontiers;
};
int32_t PoseHeadingLabel(const LabelingStep& step);
Status FutureTrajectoryLabel(const WorldGrid& grid, const LabelingStep& step,
                             const IntentLabelingOptions& options, int32_t* label);
Status FrontierCollapseLabel(const WorldGrid& grid, const LabelingStep& step,
                             const IntentLabelingOptions& options, int32_t* label, bool* fallback,
                             int32_t* pivot = nullptr);

}  // namespace intentnav::sim
