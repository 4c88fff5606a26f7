// SearchSpace: where the Navigator may still look and how it gets there, on the map MapIngest
// keeps. It extracts the frontiers of the configured window (once per map change), drops the
// ones the follower gave up on, marks bumps the depth camera could not see, recovers when
// nothing reachable is left, turns frontiers and the target into a candidate set with
// geodesic distances, answers whether a point can hold the target's waypoint, plans paths
// (grid planner + FCL footprint) and says why the search has what it has (Diagnose).
// Called with the navigator's state lock held.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/candidates/visual_memory.h"
#include "intentnav/core/status.h"
#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/planning/footprint_checker.h"
#include "intentnav/planning/grid_planner.h"
#include "intentnav/runtime/latency_stats.h"
#include "intentnav/runtime/navigator_options.h"

namespace intentnav::runtime {

// Why the search has what it has to choose from (Navigator::Diagnose): what a robot engineer
// asks when the navigator reports EXHAUSTED, and what the benchmark's failure table reports.
struct SearchDiagnostics {
  int32_t frontiers = 0;    // on the map, in the configured frontier window
  int32_t given_up = 0;     // of them, suppressed because the follower gave them up
  int32_t reachable = 0;    // of the others, reachable on the planner's mask from the agent
  int32_t unreachable = 0;  // of the others, not reachable (inflation, bump marks, no path)
  bool agent_on_planner_mask = true;  // false: the agent's own cell is not traversable
  int32_t bump_cells = 0;             // cells marked occupied by MarkCollision this goal
  // More frontiers the map would have without the bump marks: marks that cut frontiers off
  // the agent's explored component (frontiers are extracted on that component only).
  int32_t behind_bump_marks = 0;
  int32_t recoveries = 0;  // selection.recoveries used for this goal
  bool target = false;     // a verified target is held
};

class SearchSpace {
 public:
  explicit SearchSpace(const NavigatorOptions& options);

  void OnGoal();   // the given-up frontiers and the recoveries are per goal
  void OnReset();  // and the bump marks and frontiers per place
  void MarkDirty() { dirty_ = true; }

  // Frontiers of the configured window, without the given-up ones, re-extracted when the map
  // changed. `birth_frame` (null: none) becomes the memory image of frontiers new to `memory`.
  Status Refresh(const map::BevMap& map, const cv::Mat* birth_frame, double birth_stamp,
                 candidates::VisualMemory* memory, LatencyStats* latency);
  const std::vector<frontier::Frontier>& frontiers() const { return frontiers_; }

  // The follower gave up on the frontier at `p`: it is not offered again this goal.
  void GiveUp(const Eigen::Vector2d& p);
  std::size_t given_up() const { return blacklist_.size(); }
  // Nothing reachable is left: forgets the given-up frontiers and the bump marks, which are
  // guesses (the map has changed since), so that the next candidate set may hold them again.
  // False when there is nothing to forget or the goal's recoveries are spent.
  bool Recover(map::BevMap* map);

  // The candidate set of `frontier_set` (and the target's navigable point) with geodesic
  // distances from the agent on the planner's traversable mask: unreachable frontiers are
  // dropped and "nearest" is geodesic. has_field: the agent's cell is on that mask.
  Status ReachableCandidates(const map::BevMap& map, const std::deque<Eigen::Vector2d>& trajectory,
                             const std::vector<frontier::Frontier>& frontier_set,
                             const std::optional<Eigen::Vector2d>& target_point,
                             std::vector<candidates::Candidate>* cands, bool* has_field);

  // Whether (x, y) can hold the target's navigable point: on the planner's mask, reachable
  // from the agent, and the robot fits there (FCL footprint) facing the way it would arrive.
  // The mask (around the agent and the first point asked, with selection.field_margin, which
  // covers every category's shift) is loaded on the first question; a loading failure stays
  // in `status`.
  struct TargetReach {
    std::vector<uint8_t> flags;
    std::optional<planning::GeodesicField> field;
    Status status;
  };
  bool TargetReachable(const map::BevMap& map, double x, double y, TargetReach* reach);

  // Navigator::PlanPath, MarkCollision, FootprintCollides and Diagnose (navigator.h).
  Status PlanPath(const map::BevMap& map, const Eigen::Vector2d& goal,
                  std::vector<Eigen::Vector2d>* path);
  void MarkCollision(map::BevMap* map, const Eigen::Vector2d& position, double yaw);
  Status FootprintCollides(const map::BevMap& map, const Eigen::Vector2d& position, double yaw,
                           bool* collides);
  Status Diagnose(map::BevMap* map, const std::deque<Eigen::Vector2d>& trajectory,
                  SearchDiagnostics* out);

  std::size_t bump_bytes() const { return bump_cells_.size() * sizeof(map::CellIndex); }

 private:
  map::CellRect FrontierWindow(const map::BevMap& map) const;
  bool Blacklisted(const Eigen::Vector2d& p) const;
  // The planner's map of `rect` (clipped to the global window).
  Status LoadPlanner(const map::BevMap& map, const map::CellRect& rect,
                     std::vector<uint8_t>* flags);
  // A window around the agent and `points`, with a margin, inside the global window.
  map::CellRect FieldWindow(const map::BevMap& map,
                            const std::vector<Eigen::Vector2d>& points) const;

  const NavigatorOptions& options_;
  frontier::FrontierExtractor extractor_;
  planning::GridPlanner planner_;
  planning::FootprintChecker footprint_;
  bool dirty_ = true;
  std::vector<frontier::Frontier> frontiers_;
  std::vector<Eigen::Vector2d> blacklist_;
  // Cells MarkCollision turned occupied (they were free or unknown before), oldest first, and
  // how many times this goal they and the blacklist were forgotten (selection.recoveries).
  std::deque<map::CellIndex> bump_cells_;
  int recoveries_ = 0;
};

}  // namespace intentnav::runtime
