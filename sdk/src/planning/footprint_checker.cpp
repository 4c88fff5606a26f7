#include "intentnav/planning/footprint_checker.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <string>

#include <fcl/fcl.h>

#include "intentnav/map/cell_flags.h"

namespace intentnav::planning {
namespace {

// Guards FirstCollision against a step so small that the loop would never end.
constexpr double kMaxSamples = 1e7;

bool FinitePositive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

struct FootprintChecker::Shapes {
  std::shared_ptr<fcl::CollisionGeometryd> robot;
  std::shared_ptr<fcl::Boxd> cell;  // r x r x height, centred on the cell
  bool box = false;
  double half_length = 0.0;  // box half extents, margin included
  double half_width = 0.0;
  double bound_radius = 0.0;  // circumscribed radius, margin included
};

FootprintChecker::FootprintChecker(const FootprintOptions& options) : options_(options) {}

Status FootprintChecker::Validate(const FootprintOptions& o) {
  if (o.shape != FootprintShape::kBox && o.shape != FootprintShape::kCylinder)
    return Status(StatusCode::kInvalidArgument, "footprint shape is unknown");
  if (o.shape == FootprintShape::kBox) {
    if (!FinitePositive(o.length))
      return Status(StatusCode::kInvalidArgument, "footprint length must be finite and > 0");
    if (!FinitePositive(o.width))
      return Status(StatusCode::kInvalidArgument, "footprint width must be finite and > 0");
  } else if (!FinitePositive(o.radius)) {
    return Status(StatusCode::kInvalidArgument, "footprint radius must be finite and > 0");
  }
  if (!FinitePositive(o.height))
    return Status(StatusCode::kInvalidArgument, "footprint height must be finite and > 0");
  if (!std::isfinite(o.margin) || o.margin < 0.0)
    return Status(StatusCode::kInvalidArgument, "footprint margin must be finite and >= 0");
  return Status::Ok();
}

Status FootprintChecker::SetMap(const uint8_t* flags, const map::CellRect& window,
                                double resolution, bool unknown_is_obstacle) {
  if (flags == nullptr) return Status(StatusCode::kNullArgument, "footprint map flags are NULL");
  const int64_t row_end = static_cast<int64_t>(window.row0) + window.rows;
  const int64_t col_end = static_cast<int64_t>(window.col0) + window.cols;
  if (window.rows <= 0 || window.cols <= 0 || window.area() > (1u << 26) || row_end > INT32_MAX ||
      col_end > INT32_MAX) {
    return Status(StatusCode::kInvalidArgument, "footprint map window must be 1..2^26 cells");
  }
  if (!std::isfinite(resolution))
    return Status(StatusCode::kNonFinite, "footprint map resolution is not finite");
  if (!(resolution > 0.0))
    return Status(StatusCode::kInvalidArgument, "footprint map resolution must be positive");
  INTENTNAV_RETURN_IF_ERROR(Validate(options_));

  // Build everything aside and commit with non-throwing moves, so a failure changes nothing.
  std::shared_ptr<Shapes> shapes;
  std::vector<uint8_t> blocked;
  try {
    shapes = std::make_shared<Shapes>();
    const double m = options_.margin, h = options_.height;
    if (options_.shape == FootprintShape::kBox) {
      shapes->box = true;
      shapes->half_length = 0.5 * options_.length + m;
      shapes->half_width = 0.5 * options_.width + m;
      shapes->bound_radius = std::hypot(shapes->half_length, shapes->half_width);
      shapes->robot =
          std::make_shared<fcl::Boxd>(2.0 * shapes->half_length, 2.0 * shapes->half_width, h);
    } else {
      shapes->bound_radius = options_.radius + m;
      shapes->robot = std::make_shared<fcl::Cylinderd>(shapes->bound_radius, h);
    }
    // Same height and z centre as the robot: the 3D overlap is exactly the planar one.
    shapes->cell = std::make_shared<fcl::Boxd>(resolution, resolution, h);
    shapes->robot->computeLocalAABB();
    shapes->cell->computeLocalAABB();
    const uint8_t unknown_bit = unknown_is_obstacle ? 1 : 0;
    blocked.resize(window.area());
    for (std::size_t i = 0; i < blocked.size(); ++i) {
      const bool occupied = (flags[i] & map::kOccupied) != 0;
      const bool unknown = (flags[i] & map::kExplored) == 0;
      blocked[i] = occupied || (unknown && unknown_bit) ? 1 : 0;
    }
  } catch (const std::bad_alloc&) {
    return Status(StatusCode::kOutOfMemory, "footprint map allocation failed");
  } catch (const std::exception& e) {
    return Status(StatusCode::kInternal, std::string("footprint geometry: ") + e.what());
  }
  shapes_ = std::move(shapes);
  blocked_ = std::move(blocked);
  window_ = window;
  resolution_ = resolution;
  return Status::Ok();
}

bool FootprintChecker::CollidesUnchecked(const Eigen::Vector2d& p, double yaw) const {
  const Shapes& s = *shapes_;
  const double c = std::cos(yaw), sn = std::sin(yaw);
  // Half extents of the rotated footprint's axis-aligned box: only cells overlapping it can
  // collide, so the flag grid is scanned over that box and nothing else reaches FCL.
  double ex = s.bound_radius, ey = s.bound_radius;
  if (s.box) {
    ex = std::abs(c) * s.half_length + std::abs(sn) * s.half_width;
    ey = std::abs(sn) * s.half_length + std::abs(c) * s.half_width;
  }
  const double r = resolution_;
  const map::GridGeometry geo(r);
  const Eigen::Vector2d nw = geo.WindowCorner(window_);
  const Eigen::Vector2d se = nw + Eigen::Vector2d(window_.cols * r, -window_.rows * r);
  // Outside the window is free; clamping to it first keeps WorldToCell within int32.
  if (p.x() + ex < nw.x() || p.x() - ex > se.x() || p.y() + ey < se.y() || p.y() - ey > nw.y())
    return false;
  const map::CellIndex lo =
      geo.WorldToCell(std::max(p.x() - ex, nw.x()), std::min(p.y() + ey, nw.y()));
  const map::CellIndex hi =
      geo.WorldToCell(std::min(p.x() + ex, se.x()), std::max(p.y() - ey, se.y()));
  const int32_t row0 = std::max(lo.row, window_.row0);
  const int32_t row1 = std::min(hi.row, window_.row0 + window_.rows - 1);
  const int32_t col0 = std::max(lo.col, window_.col0);
  const int32_t col1 = std::min(hi.col, window_.col0 + window_.cols - 1);

  const fcl::Transform3d robot_tf = fcl::Transform3d(
      Eigen::Translation3d(p.x(), p.y(), 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const fcl::CollisionRequestd request;  // boolean answer: one contact, no contact details
  const double half = 0.5 * r, r2 = s.bound_radius * s.bound_radius;
  for (int32_t row = row0; row <= row1; ++row) {
    const uint8_t* line =
        blocked_.data() + static_cast<std::size_t>(row - window_.row0) * window_.cols;
    for (int32_t col = col0; col <= col1; ++col) {
      if (!line[col - window_.col0]) continue;
      const Eigen::Vector2d centre = geo.CellCentre({row, col});
      // Cheap reject: the square's nearest point lies outside the bounding circle.
      const double dx = std::max(std::abs(centre.x() - p.x()) - half, 0.0);
      const double dy = std::max(std::abs(centre.y() - p.y()) - half, 0.0);
      if (dx * dx + dy * dy > r2) continue;
      const fcl::Transform3d cell_tf(Eigen::Translation3d(centre.x(), centre.y(), 0.0));
      fcl::CollisionResultd result;
      if (fcl::collide(s.robot.get(), robot_tf, s.cell.get(), cell_tf, request, result) > 0)
        return true;
    }
  }
  return false;
}

Status FootprintChecker::Collides(const Eigen::Vector2d& position, double yaw,
                                  bool* collides) const {
  if (collides == nullptr) return Status(StatusCode::kNullArgument, "collides output is NULL");
  if (!position.allFinite() || !std::isfinite(yaw))
    return Status(StatusCode::kNonFinite, "footprint pose is not finite");
  if (!ready()) return Status(StatusCode::kNotReady, "footprint checker has no map");
  // FCL may throw (allocation, solver failures); nothing escapes the core as an exception.
  try {
    *collides = CollidesUnchecked(position, yaw);
  } catch (const std::bad_alloc&) {
    return Status(StatusCode::kOutOfMemory, "footprint collision check ran out of memory");
  } catch (const std::exception& e) {
    return Status(StatusCode::kInternal, std::string("footprint collision check: ") + e.what());
  } catch (...) {
    return Status(StatusCode::kInternal, "footprint collision check failed");
  }
  return Status::Ok();
}

Status FootprintChecker::FirstCollision(const std::vector<Eigen::Vector2d>& path, int* index,
                                        double step) const {
  if (index == nullptr) return Status(StatusCode::kNullArgument, "collision index output is NULL");
  if (!std::isfinite(step)) return Status(StatusCode::kNonFinite, "path step is not finite");
  if (step < 0.0) return Status(StatusCode::kInvalidArgument, "path step must be >= 0");
  for (const Eigen::Vector2d& p : path) {
    if (!p.allFinite()) return Status(StatusCode::kNonFinite, "path point is not finite");
  }
  if (path.size() > static_cast<std::size_t>(INT32_MAX))
    return Status(StatusCode::kInvalidArgument, "path has too many points");
  if (!ready()) return Status(StatusCode::kNotReady, "footprint checker has no map");
  const double h = step > 0.0 ? step : 0.5 * resolution_;
  const std::size_t n = path.size();
  double samples = static_cast<double>(n);
  for (std::size_t i = 0; i + 1 < n; ++i) samples += std::ceil((path[i + 1] - path[i]).norm() / h);
  if (!(samples <= kMaxSamples))
    return Status(StatusCode::kInvalidArgument, "path step is too small for the path length");

  // Segment yaws; a zero-length segment keeps the previous yaw (leading ones take the first
  // defined yaw) so a repeated point does not snap the body to yaw 0.
  auto segment_yaw = [&](std::size_t i, double* yaw) {
    const Eigen::Vector2d d = path[i + 1] - path[i];
    if (d.x() == 0.0 && d.y() == 0.0) return false;
    *yaw = std::atan2(d.y(), d.x());
    return true;
  };
  double yaw = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (segment_yaw(i, &yaw)) break;
  }
  int found = -1;
  try {
    if (n == 1 && CollidesUnchecked(path[0], yaw)) found = 0;
    for (std::size_t i = 0; i + 1 < n && found < 0; ++i) {
      segment_yaw(i, &yaw);
      const Eigen::Vector2d d = path[i + 1] - path[i];
      const double len = d.norm();
      // Samples at j*h strictly before the end; the end pose (vertex i+1, incoming yaw) follows.
      const int64_t m = static_cast<int64_t>(std::ceil(len / h));
      for (int64_t j = 0; j < m && found < 0; ++j) {
        const Eigen::Vector2d q = path[i] + d * (static_cast<double>(j) * h / len);
        if (CollidesUnchecked(q, yaw)) found = static_cast<int>(i);
      }
      if (found < 0 && CollidesUnchecked(path[i + 1], yaw)) found = static_cast<int>(i + 1);
    }
  } catch (const std::bad_alloc&) {
    return Status(StatusCode::kOutOfMemory, "footprint path check ran out of memory");
  } catch (const std::exception& e) {
    return Status(StatusCode::kInternal, std::string("footprint path check: ") + e.what());
  } catch (...) {
    return Status(StatusCode::kInternal, "footprint path check failed");
  }
  *index = found;
  return Status::Ok();
}

}  // namespace intentnav::planning
