// The candidate set of one decision (paper section 3.1, appendix D): the frontiers in their
// extraction order, then the accepted target last, at most 32, with IDs defined per step.
// Each candidate carries its world position, its pixel in the local BEV crop, its type, the
// geometry feature f_i of eq. 4 and, when a distance field from the agent is given, its
// geodesic distance (unreachable frontiers are dropped).
#pragma once

#include <deque>
#include <limits>
#include <optional>
#include <vector>

#include "intentnav/candidates/geometry_feature.h"
#include "intentnav/core/status.h"
#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/planning/geodesic_field.h"
#include "intentnav/policy/prompt.h"

namespace intentnav::candidates {

struct Candidate {
  int id = 0;  // position in the set: the <id_k> token
  policy::CandidateType type = policy::CandidateType::kFrontier;
  Eigen::Vector2d world = Eigen::Vector2d::Zero();  // m
  map::CellIndex cell;                              // global cell
  PixelPosition
      pixel;  // in the local crop; candidates beyond it sit on its border along their bearing
  bool inside_crop = true;
  GeometryFeature feature{0.0, 0.0, 1.0};
  double geodesic =
      std::numeric_limits<double>::quiet_NaN();  // m from the agent (NaN: not computed)
  uint32_t frontier_size = 0;                    // cells (frontiers only)
  // m from the nearest point of the agent's own trajectory (NaN: no trajectory yet). Small
  // for a frontier in a room the agent has already walked through, large for one it has only
  // seen into: the SDK's stand-in for "has this room been entered".
  double trajectory_distance = std::numeric_limits<double>::quiet_NaN();
};

struct CandidateSetInput {
  const std::vector<frontier::Frontier>* frontiers = nullptr;
  std::optional<Eigen::Vector2d> target;  // the verified target's navigable point (m)
  map::CellRect crop;                     // the local window (448^2)
  double resolution = 0.05;
  Eigen::Vector2d agent = Eigen::Vector2d::Zero();       // m
  double agent_yaw = 0.0;                                // rad
  const planning::GeodesicField* agent_field = nullptr;  // distances from the agent (optional)
  // A frontier cell borders unknown space and is often inside the obstacle inflation: its
  // distance is the smallest over the cells within this radius (m) plus the offset to it.
  double reach_radius = 0.0;
  int max_candidates = policy::kMaxCandidateIds;
};

Status BuildCandidateSet(const CandidateSetInput& input, std::vector<Candidate>* out);

// The index of the frontier nearest `position` within `radius` (m), -1 when none is that
// near. The navigator marks the followed frontier this way (policy::kFollowedRadius), and the
// labelling tool the demonstrator's recorded waypoint, so both mean the same frontier.
int32_t NearestFrontierWithin(const std::vector<Candidate>& set, const Eigen::Vector2d& position,
                              double radius);

// Sets every candidate's trajectory_distance to its distance from the nearest of `trajectory`
// (the agent's past positions, m); NaN for all when the trajectory is empty.
void SetTrajectoryDistances(const std::deque<Eigen::Vector2d>& trajectory,
                            std::vector<Candidate>* set);

}  // namespace intentnav::candidates
