#include "intentnav/candidates/candidate_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace intentnav::candidates {
namespace {

// Pixel of a global cell in the crop, pulled onto the crop border along the ray from the
// agent when it lies outside.
PixelPosition CropPixel(const map::CellIndex& cell, const map::CellRect& crop,
                        const PixelPosition& agent, bool* inside) {
  PixelPosition p{static_cast<double>(cell.row - crop.row0),
                  static_cast<double>(cell.col - crop.col0)};
  const double max_r = crop.rows - 1, max_c = crop.cols - 1;
  *inside = p.row >= 0 && p.col >= 0 && p.row <= max_r && p.col <= max_c;
  if (*inside) return p;
  const double dr = p.row - agent.row, dc = p.col - agent.col;
  double t = 1.0;
  if (dr > 0) t = std::min(t, (max_r - agent.row) / dr);
  if (dr < 0) t = std::min(t, -agent.row / dr);
  if (dc > 0) t = std::min(t, (max_c - agent.col) / dc);
  if (dc < 0) t = std::min(t, -agent.col / dc);
  return PixelPosition{agent.row + t * dr, agent.col + t * dc};
}

}  // namespace

namespace {

// Geodesic distance of `cell`, or of the best cell within `radius` cells plus the straight
// offset to it (inf when none is reachable).
double DistanceNear(const planning::GeodesicField& field, const map::CellIndex& cell, int radius,
                    double resolution) {
  double best = field.DistanceAtCell(cell);
  for (int dr = -radius; dr <= radius; ++dr) {
    for (int dc = -radius; dc <= radius; ++dc) {
      const int d2 = dr * dr + dc * dc;
      if (d2 == 0 || d2 > radius * radius) continue;
      const double d = field.DistanceAtCell({cell.row + dr, cell.col + dc});
      if (std::isfinite(d))
        best = std::min(best, d + std::sqrt(static_cast<double>(d2)) * resolution);
    }
  }
  return best;
}

}  // namespace

Status BuildCandidateSet(const CandidateSetInput& in, std::vector<Candidate>* out) {
  if (out == nullptr || in.frontiers == nullptr)
    return Status(StatusCode::kNullArgument, "frontiers or output is NULL");
  if (in.crop.rows <= 0 || in.crop.cols <= 0)
    return Status(StatusCode::kInvalidArgument, "crop is empty");
  if (in.max_candidates < 1 || in.max_candidates > policy::kMaxCandidateIds) {
    return Status(StatusCode::kInvalidArgument, "max_candidates must be in [1, 32]");
  }
  if (!in.agent.allFinite() || !std::isfinite(in.agent_yaw) ||
      (in.target && !in.target->allFinite())) {
    return Status(StatusCode::kNonFinite, "agent pose or target is not finite");
  }
  const map::GridGeometry g(in.resolution);
  const map::CellIndex agent_cell = g.WorldToCell(in.agent.x(), in.agent.y());
  const PixelPosition agent_px{static_cast<double>(agent_cell.row - in.crop.row0),
                               static_cast<double>(agent_cell.col - in.crop.col0)};
  const int frontier_slots = in.max_candidates - (in.target ? 1 : 0);
  const int reach_cells =
      std::isfinite(in.reach_radius) && in.reach_radius > 0.0
          ? static_cast<int>(std::min(64.0, std::ceil(in.reach_radius / in.resolution)))
          : 0;
  std::vector<Candidate> set;
  auto add = [&](policy::CandidateType type, const map::CellIndex& cell,
                 const Eigen::Vector2d& world, uint32_t size) -> Status {
    Candidate c;
    c.id = static_cast<int>(set.size());
    c.type = type;
    c.world = world;
    c.cell = cell;
    c.frontier_size = size;
    c.pixel = CropPixel(cell, in.crop, agent_px, &c.inside_crop);
    // The feature uses the true position, not the clamped pixel.
    const PixelPosition true_px{static_cast<double>(cell.row - in.crop.row0),
                                static_cast<double>(cell.col - in.crop.col0)};
    INTENTNAV_RETURN_IF_ERROR(
        ComputeGeometryFeature(true_px, agent_px, in.agent_yaw, in.crop.cols, &c.feature));
    if (in.agent_field)
      c.geodesic = DistanceNear(*in.agent_field, cell, reach_cells, in.resolution);
    set.push_back(c);
    return Status::Ok();
  };
  for (const frontier::Frontier& f : *in.frontiers) {
    if (static_cast<int>(set.size()) >= frontier_slots) break;
    if (in.agent_field &&
        !std::isfinite(DistanceNear(*in.agent_field, f.cell, reach_cells, in.resolution)))
      continue;  // unreachable
    INTENTNAV_RETURN_IF_ERROR(add(policy::CandidateType::kFrontier, f.cell, f.position, f.size));
  }
  if (in.target) {
    const map::CellIndex cell = g.WorldToCell(in.target->x(), in.target->y());
    INTENTNAV_RETURN_IF_ERROR(add(policy::CandidateType::kTarget, cell, *in.target, 0));
    // The target stays offered when the current field cannot reach it (its navigable point
    // was reachable when it was accepted; the map may have closed a doorway since): its
    // distance is unknown, not infinite.
    if (!std::isfinite(set.back().geodesic))
      set.back().geodesic = std::numeric_limits<double>::quiet_NaN();
  }
  *out = std::move(set);
  return Status::Ok();
}

int32_t NearestFrontierWithin(const std::vector<Candidate>& set, const Eigen::Vector2d& position,
                              double radius) {
  int32_t best = -1;
  double best_d = radius;
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (set[i].type != policy::CandidateType::kFrontier) continue;
    const double d = (set[i].world - position).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int32_t>(i);
    }
  }
  return best;
}

void SetTrajectoryDistances(const std::deque<Eigen::Vector2d>& trajectory,
                            std::vector<Candidate>* set) {
  if (set == nullptr) return;
  for (Candidate& c : *set) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : trajectory) best = std::min(best, (p - c.world).squaredNorm());
    c.trajectory_distance =
        trajectory.empty() ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(best);
  }
}

}  // namespace intentnav::candidates
