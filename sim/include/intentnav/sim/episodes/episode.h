// ObjectNav episodes on procedural houses (objectnav-conventions.md): start pose, goal
// category with every instance of it, view points (navigable cells within 1.0 m of the
// object surface from which the object is visible at camera height), the geodesic start
// distance, 500-action limit. Saved as Habitat-like JSON.
#pragma once

#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/world_grid.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {

// The ObjectNav goal categories (HM3D 6).
const std::vector<std::string>& ObjectNavGoalCategories();

struct GoalInstance {
  int32_t instance_id = 0;
  std::string category;
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();  // footprint
  double z_min = 0.0, z_max = 0.0;
  std::vector<Eigen::Vector2d> view_points;
};

struct Episode {
  std::string episode_id;
  uint32_t house_seed = 0;
  std::string scene_id;  // "intentnav/house_<seed>"
  Eigen::Vector2d start_position = Eigen::Vector2d::Zero();
  double start_yaw = 0.0;
  std::string object_category;
  std::vector<GoalInstance> goals;
  double geodesic_distance = 0.0;  // m, start to the nearest view point
  int32_t max_actions = 500;
};

struct EpisodeOptions {
  AgentBody body;
  double camera_height = 0.88;
  double view_distance = 1.0;  // m from the object's surface
  double min_geodesic = 1.0;   // m
  double max_geodesic = 30.0;  // m
};

// View points of one object: navigable cells within view_distance of its footprint with a
// clear line of sight from camera height to the object.
std::vector<Eigen::Vector2d> ComputeViewPoints(const House& house, const WorldGrid& grid,
                                               const PlacedObject& object, const EpisodeOptions& o);

// Up to `count` episodes of one house, reproducible from (house seed, episode seed). Every
// episode is solvable with the discrete action space (PlanDiscreteActions finds a plan).
Status GenerateEpisodes(const House& house, int32_t count, uint32_t episode_seed,
                        const EpisodeOptions& options, std::vector<Episode>* out);

// JSON (Habitat ObjectNav-like fields; positions as [x, y, z] in the SDK's z-up world).
Status SaveEpisodes(const std::string& path, const std::vector<Episode>& episodes);
Status LoadEpisodes(const std::string& path, std::vector<Episode>* episodes);

// House seed range [begin, end) of "train", "val" or "test" (house.h); kInvalidArgument
// for any other name.
Status SplitSeeds(const std::string& split, uint32_t* begin, uint32_t* end);

}  // namespace intentnav::sim
