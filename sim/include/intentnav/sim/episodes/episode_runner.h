// Running and recording episodes: an agent steps through a house under a policy, every step
// is recorded in the Habitat-Web reference_replay shape (action + agent state; a dummy STOP
// holds the start state), and any recorded trajectory is scored with the simulator's episode
// metrics (episode_metrics.h).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_metrics.h"

namespace intentnav::sim {

struct RecordedStep {
  Action action = Action::kStop;
  AgentState state;  // after the action
  // The waypoint the navigator was following when the action was chosen (world, m): the
  // demonstrator's intent, which a human demonstration does not record. Written to and read
  // from our reference_replay files as "intent"; absent when there was none.
  std::optional<Eigen::Vector2d> intent;
};

struct RecordedEpisode {
  std::string episode_id;
  std::string scene_id;
  std::string object_category;
  std::vector<RecordedStep> steps;  // steps[0]: dummy STOP with the start state
};

// Discrete policy: next action from the current state and whether the last move collided.
using DiscretePolicy = std::function<Action(const AgentState&, int32_t step, bool collided)>;
// Continuous policy: body velocities (vx, vy, wz) for the next control period.
using VelocityPolicy =
    std::function<Eigen::Vector3d(const AgentState&, int32_t step, bool collided)>;

// The goals' geodesic field on the world grid (sources: every view point).
Status GoalField(const WorldGrid& grid, const Episode& episode, planning::GeodesicField* field);

// Runs until STOP or episode.max_actions actions.
Status RunDiscreteEpisode(const WorldGrid& grid, const Episode& episode,
                          const DiscretePolicy& policy, RecordedEpisode* out);
// Runs `periods` control periods of `period` seconds with a motion profile, then STOPs (or
// earlier when the policy returns NaN). Steps are recorded as Action::kOther.
Status RunContinuousEpisode(const WorldGrid& grid, const Episode& episode,
                            const MotionProfile& profile, double period, int32_t periods,
                            const VelocityPolicy& policy, RecordedEpisode* out);

// Shortest action sequence (hybrid A* over positions and the 12 headings, guided by the goal
// field) from `start` to a view-point cell, ending with STOP; kNotReady when none exists.
Status PlanDiscreteActions(const WorldGrid& grid, const planning::GeodesicField& field,
                           const AgentState& start, const DiscreteActionSpace& actions,
                           std::vector<Action>* plan);

// A privileged policy that plans once with PlanDiscreteActions and replays the plan: the
// reference for "every goal is reachable with the real action space" and a metric sanity
// check. `grid` and `field` must outlive the policy.
DiscretePolicy MakeOracleDiscretePolicy(const WorldGrid& grid, const planning::GeodesicField& field,
                                        const DiscreteActionSpace& actions = {});

Trajectory ToTrajectory(const RecordedEpisode& episode);
Status ScoreEpisode(const WorldGrid& grid, const Episode& episode, const RecordedEpisode& recorded,
                    EpisodeMetrics* metrics);

// reference_replay JSON: {"frame": "intentnav_z_up", "episodes": [{episode_id, scene_id,
// object_category, reference_replay: [{action, agent_state: {position [x, y, z],
// rotation [w, x, y, z]}, intent [x, y] (optional)}]}]}, in the SDK's z-up world. The loader also
// reads Habitat-Web's own files (no "frame" key; gunzip the .json.gz first): y-up positions, [x, y,
// z, w] quaternions, actions in any case (LOOK_UP / LOOK_DOWN kept; the labeler drops them),
// sensor_data ignored.
inline constexpr const char* kIntentNavReplayFrame = "intentnav_z_up";
Status SaveReferenceReplay(const std::string& path, const std::vector<RecordedEpisode>& episodes);
Status LoadReferenceReplay(const std::string& path, std::vector<RecordedEpisode>* episodes);

const char* ActionName(Action action);

}  // namespace intentnav::sim
