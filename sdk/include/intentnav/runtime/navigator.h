// Navigator: the SDK's runtime object (docs/architecture.md), a thin front over its parts:
// - MapIngest (map_ingest.h): validates and timestamps sensor input, looks poses up in the
//   pose history, feeds the map integrators, keeps the frames that localise detections;
// - SearchSpace (search_space.h): frontiers, given-up frontiers, bump marks, recovery,
//   reachable candidates, path planning;
// - DecisionLoop (decision_loop.h): the search's state machine and decision triggers;
// - SelectionWorker (selection_worker.h): the selector on its own thread, its watchdog and
//   fallback, so Update() never waits for a selector;
// with the visual memory and the target verifier between them. Each Update() resolves a
// finished selection, refreshes the frontiers, advances the state machine and, on a trigger,
// builds the candidate set, BEV render and prompt (decision_request.h) for the worker.
//
// Threading: every public method is thread-safe (one state mutex over all parts; the selector
// runs outside it on the worker thread, which shares only a small channel, with its own
// mutex, with the navigator). The waypoint callback runs on the thread calling Update(),
// outside the lock. Every method leaves the state unchanged when it returns an error.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/core/status.h"
#include "intentnav/policy/prompt.h"
#include "intentnav/policy/selector.h"
#include "intentnav/runtime/decision_loop.h"
#include "intentnav/runtime/decision_request.h"
#include "intentnav/runtime/latency_stats.h"
#include "intentnav/runtime/navigator_options.h"
#include "intentnav/runtime/search_space.h"
#include "intentnav/runtime/selection_worker.h"
#include "intentnav/runtime/sensor_frames.h"

namespace intentnav::runtime {

enum class NavState : int {
  kIdle = 0,        // no goal
  kSweeping = 1,    // the 12-step panoramic start: turn in place (left)
  kDeciding = 2,    // waiting for the first decision of the episode
  kNavigating = 3,  // following `waypoint`
  kStop = 4,        // the verified target is reached
  kExhausted = 5,   // no reachable candidate is left
};

// Lower-case name of a state ("navigating"), for logs and reports.
const char* NavStateName(NavState state);

struct UpdateResult {
  NavState state = NavState::kIdle;
  bool has_waypoint = false;
  Waypoint waypoint;                 // the followed waypoint (world, m)
  uint64_t decision = 0;             // id of the decision that chose it (0: none yet)
  bool new_decision = false;         // a decision was applied during this call
  Trigger trigger = Trigger::kNone;  // of the decision requested during this call, if any
  int32_t candidates = 0;            // in the latest decision
  // The followed decision was made by selection.fallback (the selector failed or timed out).
  bool fallback = false;
};

using WaypointCallback = std::function<void(const WaypointEvent&)>;

class Navigator {
 public:
  static Status Create(const NavigatorOptions& options, std::unique_ptr<Navigator>* out);
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  // --- ingest -------------------------------------------------------------------------
  Status PushPose(double stamp, const Pose3& body_pose);
  Status PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats = nullptr);
  Status PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats = nullptr);
  // The latest RGB frame becomes the birth frame of frontiers first seen after it.
  Status PushRgb(const RgbFrame& frame);
  // Detections of the RGB frame at `stamp`; localised with the depth frame nearest in time
  // (within selection.detection_sync) or, for LiDAR-only robots, by ray casting the box
  // bearing in the obstacle map.
  Status PushDetections(double stamp, const std::vector<target::Detection>& detections);

  // --- episode ------------------------------------------------------------------------
  // Starts a search: clears the target, decisions and visual memory (not the map) and, when
  // selection.sweep_angle > 0, begins with the panoramic sweep.
  Status SetGoal(const std::string& category);
  // Forgets the map, poses, memory and goal (a new episode in a new place).
  Status Reset();
  // Replaces the selector (the C plug-in or a learned model). NULL: back to the configured
  // baseline. A decision in flight is still resolved by the previous selector.
  // Watchdog (selection.timeout / fallback): a selector that does not answer in time is
  // abandoned: its worker thread is detached and left to finish (the late answer is
  // discarded; the thread keeps the Selector alive through a shared_ptr and touches nothing
  // of the navigator), and a fresh worker serves the next decision. ~Navigator() waits at
  // most selection.timeout s of wall time for a running selector, then detaches it the same
  // way (timeout 0: it waits until the selector returns). So a plug-in must keep whatever it
  // uses (its user_data) valid until its Select returns, even past the navigator's life.
  Status SetSelector(std::unique_ptr<policy::Selector> selector);
  void SetWaypointCallback(WaypointCallback callback);

  // Applies a finished selection, checks the decision triggers and, when one fires, hands a
  // new candidate set to the worker. Never waits for the selector.
  // Update() with `now` before the previous Update()'s (since SetGoal/Reset) is
  // kTimeBackwards and changes nothing. A selector failure, invalid answer or timeout with
  // selection.fallback none is kSelectorFailed / kTimeout, with `result` filled (the previous
  // waypoint, unchanged); with a fallback the decision is the fallback's and Update() is Ok.
  Status Update(double now, UpdateResult* result);
  // Blocks until no selection is in flight or `timeout` seconds passed (kTimeout). For
  // deterministic offline runs: Update(); WaitForDecision(); Update().
  Status WaitForDecision(double timeout);
  // Forces a decision at the next Update(). blacklist_current: the followed frontier is
  // unreachable in practice (the follower gave up); it is not offered again this episode.
  Status RequestDecision(bool blacklist_current);

  // --- queries ------------------------------------------------------------------------
  Status Window(MapWindow window, map::CellRect* rect) const;
  // One layer of a window as 0 / 255, row-major with `stride` bytes per row.
  Status ReadLayer(MapWindow window, map::Layer layer, uint8_t* dst, std::size_t stride) const;
  // Frontiers of the configured window (also refreshes the visual memory's birth frames).
  Status ExtractFrontiers(std::vector<frontier::Frontier>* out);
  // Counts frontiers by what keeps them from being chosen, on the current map (kNotReady
  // before the first pose). Does not change the search.
  Status Diagnose(SearchDiagnostics* out);
  // The latest decision (kNotReady before the first).
  Status LastDecision(DecisionRecord* out) const;
  // Decoded memory image of candidate `index` of the latest decision (RGB).
  Status CandidateImage(int32_t index, cv::Mat* rgb) const;
  // Renders the current local crop with the latest decision's candidates (RGB 448 x 448).
  Status RenderBev(bool draw_ids, cv::Mat* rgb) const;
  // The accepted target, if any.
  std::optional<target::TargetHypothesis> target() const;
  // A path (world points, agent first) to `goal` on the current map, obstacles inflated by
  // planner.robot_radius; its poses are checked against the FCL footprint and a colliding
  // path is cut before the first collision. kNotReady when unreachable.
  Status PlanPath(const Eigen::Vector2d& goal, std::vector<Eigen::Vector2d>* path) const;
  // A commanded forward move that did not happen (odometry shows no motion): marks an
  // obstacle strip across the heading just in front of the footprint, so the planner routes
  // around what depth could not see (closer than its minimum range, or below the camera).
  Status MarkCollision(const Eigen::Vector2d& position, double yaw);
  // Footprint collision of a pose on the current map (FCL).
  Status FootprintCollides(const Eigen::Vector2d& position, double yaw, bool* collides) const;

  // Watchdog and validation counters of the selector.
  SelectorStats selector_stats() const;

  // Latency of every module since construction or ResetLatency() (Reset() keeps it, so one
  // navigator reused across episodes reports the whole run).
  LatencyReport Latency() const;
  void ResetLatency();

  const NavigatorOptions& options() const { return options_; }
  std::size_t map_memory_bytes() const;
  std::size_t memory_bytes() const;  // map tiles + visual memory + trajectory + pose history
  double resolution() const { return options_.map.resolution; }

 private:
  explicit Navigator(const NavigatorOptions& options);
  struct Impl;
  mutable std::mutex mutex_;  // guards *impl_ (every part); the selector thread never takes it
  std::unique_ptr<Impl> impl_;
  NavigatorOptions options_;
};

}  // namespace intentnav::runtime
