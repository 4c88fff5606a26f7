#include <algorithm>
#include <cmath>
#include <random>

#include "intentnav/planning/geodesic_field.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::sim {
namespace {

// Uniform integer in [0, n) from mt19937 without std distributions (portable results).
uint32_t Uniform(std::mt19937& rng, uint32_t n) {
  const uint64_t x = static_cast<uint64_t>(rng()) * n;
  return static_cast<uint32_t>(x >> 32);
}

Eigen::Vector2d NearestOnBox(const Eigen::Vector2d& p, const Eigen::Vector2d& lo,
                             const Eigen::Vector2d& hi) {
  return p.cwiseMax(lo).cwiseMin(hi);
}

}  // namespace

const std::vector<std::string>& ObjectNavGoalCategories() {
  static const std::vector<std::string> kCategories(target::kHm3dGoalCategories.begin(),
                                                    target::kHm3dGoalCategories.end());
  return kCategories;
}

std::vector<Eigen::Vector2d> ComputeViewPoints(const House& house, const WorldGrid& grid,
                                               const PlacedObject& object,
                                               const EpisodeOptions& o) {
  std::vector<Eigen::Vector2d> points;
  const planning::GridMask& nav = grid.navigable;
  const map::GridGeometry g(nav.resolution);
  const double reach = o.view_distance;
  const map::CellIndex a = g.WorldToCell(object.min.x() - reach, object.max.y() + reach);
  const map::CellIndex b = g.WorldToCell(object.max.x() + reach, object.min.y() - reach);
  for (int32_t r = a.row; r <= b.row; ++r) {
    for (int32_t c = a.col; c <= b.col; ++c) {
      if (!nav.window.Contains({r, c})) continue;
      if (!nav.cells[static_cast<std::size_t>(r - nav.window.row0) * nav.window.cols +
                     (c - nav.window.col0)])
        continue;
      const Eigen::Vector2d p = g.CellCentre({r, c});
      const Eigen::Vector2d q = NearestOnBox(p, object.min, object.max);
      const double d = (q - p).norm();
      if (d > reach) continue;
      // Line of sight from the camera to a point just inside the object's nearest face, at
      // a height the object occupies (its top for objects below the camera).
      const double z = std::clamp(o.camera_height, object.z_min + 0.02, object.z_max - 0.02);
      const Eigen::Vector3d eye(p.x(), p.y(), o.camera_height);
      const Eigen::Vector3d target(q.x(), q.y(), z);
      const Eigen::Vector3d dir = target - eye;
      const double len = dir.norm();
      if (len < 1e-6) continue;
      const double hit = house.scene.Cast(eye, dir / len);
      if (hit >= len - 0.03) points.push_back(p);
    }
  }
  return points;
}

Status GenerateEpisodes(const House& house, int32_t count, uint32_t episode_seed,
                        const EpisodeOptions& options, std::vector<Episode>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "episode output is NULL");
  if (count < 0 || count > 100000)
    return Status(StatusCode::kInvalidArgument, "episode count must be in [0, 100000]");
  WorldGrid grid;
  INTENTNAV_RETURN_IF_ERROR(
      BuildWorldGrid(house.scene, house.bounds_min, house.bounds_max, options.body, &grid));

  // Goal categories present in the house, with their instances and view points.
  struct Candidate {
    std::string category;
    std::vector<GoalInstance> goals;
    planning::GeodesicField field;
  };
  std::vector<Candidate> candidates;
  for (const std::string& cat : ObjectNavGoalCategories()) {
    Candidate cand;
    cand.category = cat;
    std::vector<Eigen::Vector2d> all;
    for (const PlacedObject& obj : house.objects) {
      if (obj.category != cat) continue;
      GoalInstance gi{obj.instance_id,
                      obj.category,
                      obj.min,
                      obj.max,
                      obj.z_min,
                      obj.z_max,
                      ComputeViewPoints(house, grid, obj, options)};
      if (gi.view_points.empty()) continue;
      all.insert(all.end(), gi.view_points.begin(), gi.view_points.end());
      cand.goals.push_back(std::move(gi));
    }
    if (cand.goals.empty()) continue;
    cand.field = planning::GeodesicField(planning::NoCornerCutting());
    INTENTNAV_RETURN_IF_ERROR(cand.field.ComputeFromWorld(grid.navigable, all));
    candidates.push_back(std::move(cand));
  }
  out->clear();
  if (candidates.empty()) return Status::Ok();

  std::vector<map::CellIndex> navigable_cells;
  const auto& w = grid.navigable.window;
  for (int32_t r = 0; r < w.rows; ++r) {
    for (int32_t c = 0; c < w.cols; ++c) {
      if (grid.navigable.cells[static_cast<std::size_t>(r) * w.cols + c])
        navigable_cells.push_back({w.row0 + r, w.col0 + c});
    }
  }
  if (navigable_cells.empty()) return Status::Ok();
  std::mt19937 rng(house.seed * 7919u + episode_seed);
  const map::GridGeometry g(grid.navigable.resolution);
  for (int32_t attempt = 0;
       static_cast<int32_t>(out->size()) < count && attempt < 200 * count + 100; ++attempt) {
    const Candidate& cand = candidates[Uniform(rng, static_cast<uint32_t>(candidates.size()))];
    const map::CellIndex cell =
        navigable_cells[Uniform(rng, static_cast<uint32_t>(navigable_cells.size()))];
    const double geo = cand.field.DistanceAtCell(cell);
    if (!std::isfinite(geo) || geo < options.min_geodesic || geo > options.max_geodesic) continue;
    const double yaw = (static_cast<double>(Uniform(rng, 360)) - 180.0) * M_PI / 180.0;
    // Solvable with the real action space: the 8-connected geodesic can pass gaps that 0.25 m
    // straight moves on 12 headings cannot.
    std::vector<Action> plan;
    if (!PlanDiscreteActions(grid, cand.field, AgentState{g.CellCentre(cell), yaw},
                             DiscreteActionSpace{}, &plan)
             .ok()) {
      continue;
    }
    Episode e;
    e.house_seed = house.seed;
    e.scene_id = "intentnav/house_" + std::to_string(house.seed);
    e.episode_id = e.scene_id + "/ep_" + std::to_string(out->size());
    e.start_position = g.CellCentre(cell);
    e.start_yaw = yaw;
    e.object_category = cand.category;
    e.goals = cand.goals;
    e.geodesic_distance = geo;
    out->push_back(std::move(e));
  }
  return Status::Ok();
}

Status SplitSeeds(const std::string& split, uint32_t* begin, uint32_t* end) {
  if (begin == nullptr || end == nullptr)
    return Status(StatusCode::kNullArgument, "seed range output is NULL");
  if (split == "val") {
    *begin = kValSeedBegin;
    *end = kValSeedEnd;
  } else if (split == "test") {
    *begin = kTestSeedBegin;
    *end = kTestSeedEnd;
  } else if (split == "train") {
    *begin = kTrainSeedBegin;
    *end = kTrainSeedEnd;
  } else {
    return Status(StatusCode::kInvalidArgument,
                  "unknown split '" + split + "' (train, val or test)");
  }
  return Status::Ok();
}

}  // namespace intentnav::sim
