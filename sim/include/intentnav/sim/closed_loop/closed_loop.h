// Closed-loop ObjectNav in the synthetic world with the SDK's real Navigator in the loop.
// Per action: render RGB-D + semantics at the agent's camera, push the body pose, the depth
// frame (with the exact camera pose the renderer used), the RGB frame and the simulated
// detections; Update(); WaitForDecision(); Update() again (so runs are deterministic); the
// WaypointFollower turns the followed waypoint into a Habitat action; the sim agent applies
// it. Sim time advances by a fixed step per action, so the navigator's 5 s periodic trigger
// fires every 5 / step_seconds actions. The episode ends on STOP (the navigator reached its
// verified target, or ran out of candidates) or after episode.max_actions actions.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "intentnav/runtime/waypoint_follower.h"
#include "intentnav/sim/closed_loop/episode_outcome.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_metrics.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/scene_renderer.h"
#include "intentnav/sim/world/sensor_noise.h"
#include "intentnav/sim/world/simulated_detector.h"

namespace intentnav::sim {

// The Habitat ObjectNav RGB-D camera (objectnav-conventions.md).
struct SimCamera {
  int32_t width = 640;
  int32_t height = 480;
  double hfov = 79.0 * M_PI / 180.0;  // rad
  double mount_height = 0.88;         // m above the floor, level, looking along the body x
  DepthClip clip;                     // [0.5, 5.0] m
};

// Takes over an action from the follower: lets a scripted agent such as the demonstrator add
// behaviour (looking around on entering a room) on top of the navigator's waypoints. Called
// once per action before the follower (not when the navigator has stopped); an action
// returned is taken instead, and the follower is not consulted that step, so it never
// mistakes the turn for a blocked forward move.
using ClosedLoopActionFilter =
    std::function<std::optional<Action>(const AgentState& state, int32_t step)>;

struct ClosedLoopOptions {
  SimCamera camera;
  DiscreteActionSpace actions;
  double step_seconds = 0.25;  // sim time per action (s)
  // s of wall time WaitForDecision may block per action. Generous so that a loaded machine
  // does not change a run (past it the loop goes on with the previous waypoint, and the
  // result then depends on load; counted in decision_timeouts); a hung selector is still
  // abandoned by the navigator's own watchdog, in sim time.
  double decision_timeout = 10.0;
  DetectorOptions detector;
  DepthNoiseOptions depth_noise;  // off by default
  // Off by default: the navigator gets the true body pose and, as DepthFrame::camera_pose,
  // the exact camera pose the renderer used. On: both come from the noisy pose estimate (the
  // frame itself is still rendered at the true pose), and so does the follower's input.
  PoseNoiseOptions pose_noise;
  runtime::WaypointFollowerOptions follower;
  // Mixed with the episode id into the seed of the episode's detector and noise generators,
  // so an episode's run does not depend on which thread runs it or what ran before.
  uint32_t seed = 0;
  // Explored area after every action (for RRR): one global-window layer read per action.
  bool track_explored_area = true;
  ClosedLoopActionFilter action_filter;  // empty: the follower's action is taken
};

// Validates the options (sizes, angles, step, timeout); the navigator's own options are
// checked by Navigator::Create.
Status ValidateClosedLoopOptions(const ClosedLoopOptions& options);

// Seed of an episode's generators: FNV-1a of the episode id mixed with `seed`.
uint32_t EpisodeSeed(uint32_t seed, const std::string& episode_id);

// What an observer sees after each action (e.g. to write a video). Pointers are valid only
// during the call.
struct ClosedLoopStepView {
  int32_t step = 0;                      // action index, from 0
  double stamp = 0.0;                    // sim time of the frame (s)
  const RenderedFrame* frame = nullptr;  // the frame the navigator got before the action
  const AgentState* before = nullptr;    // state the frame was rendered at
  const AgentState* after = nullptr;     // state after the action
  Action action = Action::kStop;
  const runtime::UpdateResult* update = nullptr;
  runtime::Navigator* navigator = nullptr;
};
using ClosedLoopObserver = std::function<void(const ClosedLoopStepView&)>;

struct ClosedLoopResult {
  RecordedEpisode recorded;  // Habitat-Web shape: steps[0] is the dummy STOP at the start
  Trajectory trajectory;     // the same states with explored area and target flags
  EpisodeMetrics metrics;    // scored against the sim's ground truth
  runtime::NavState final_state = runtime::NavState::kIdle;
  int32_t actions = 0;            // actions taken (including the final STOP)
  int32_t decisions = 0;          // decisions applied
  int32_t collisions = 0;         // blocked forward moves
  int32_t forced_decisions = 0;   // RequestDecision(true) after the follower gave up
  int32_t decision_timeouts = 0;  // WaitForDecision hit decision_timeout
  std::vector<double> render_ms;  // sim render (+ noise) time of every frame
  double wall_seconds = 0.0;
  bool target_accepted = false;  // the navigator accepted a target during the episode
  // A navigator or follower call that failed mid-episode: the episode ended there (no STOP,
  // so a failure) and was scored as it stood.
  Status navigator_error;
  EpisodeOutcome outcome;  // how it ended (the failure taxonomy)
};

// Runs one episode. The navigator is Reset() and given the goal first; `world` must be the
// episode's house. Errors before the first action (bad input, Reset, SetGoal) are returned;
// a navigator error mid-episode ends the episode and is kept in out->navigator_error.
Status RunClosedLoopEpisode(runtime::Navigator* navigator, HouseWorld* world,
                            const Episode& episode, const ClosedLoopOptions& options,
                            ClosedLoopResult* out, const ClosedLoopObserver& observer = {});

// Scores a closed-loop trajectory like ScoreEpisode (same success, SPL, SoftSPL, DTG) and
// additionally fills ECR (explored: the navigator's explored cells at termination; reachable:
// the cells reachable from the start on the world grid), RRR (needs explored_area on every
// step) and the commit rate (target flags).
Status ScoreClosedLoopEpisode(const WorldGrid& grid, const Episode& episode,
                              const Trajectory& trajectory, const planning::GridMask* explored,
                              EpisodeMetrics* metrics);

// The navigator's explored layer of its global window as a GridMask (global cells).
Status ExploredMask(const runtime::Navigator& navigator, planning::GridMask* out);

}  // namespace intentnav::sim
