#include "intentnav/target/lidar_target_locator.h"

#include <cmath>

#include "intentnav/map/cell_flags.h"

namespace intentnav::target {

Status LocateByRayCast(const map::BevMap& map, const map::PinholeIntrinsics& k,
                       const Pose3& camera_pose, double box_centre_u, const LidarLocatorOptions& o,
                       Eigen::Vector2d* hit, bool* found) {
  if (hit == nullptr || found == nullptr)
    return Status(StatusCode::kNullArgument, "output is NULL");
  *found = false;
  if (!std::isfinite(box_centre_u) || !IsFinite(camera_pose) || !std::isfinite(k.fx) ||
      !std::isfinite(k.cx)) {
    return Status(StatusCode::kNonFinite, "ray input is not finite");
  }
  if (!(k.fx > 0) || !(o.max_range > 0))
    return Status(StatusCode::kInvalidArgument, "fx and max_range must be positive");
  // Bearing of the column in the world: the optical ray through (u, cy), projected on the floor.
  const Eigen::Vector3d ray =
      camera_pose.linear() * Eigen::Vector3d((box_centre_u - k.cx) / k.fx, 0.0, 1.0);
  Eigen::Vector2d dir = ray.head<2>();
  if (dir.norm() < 1e-9)
    return Status(StatusCode::kInvalidArgument, "the camera looks straight up or down");
  dir.normalize();
  const Eigen::Vector2d origin = camera_pose.translation().head<2>();
  const double step = 0.5 * map.geometry().resolution();
  const map::CellIndex start = map.geometry().WorldToCell(origin.x(), origin.y());
  for (double s = step; s <= o.max_range; s += step) {
    const Eigen::Vector2d p = origin + s * dir;
    const map::CellIndex c = map.geometry().WorldToCell(p.x(), p.y());
    if (c == start) continue;  // the robot's own cell never blocks
    if (map.grid().Get(c) & map::kOccupied) {
      *hit = map.geometry().CellCentre(c);
      *found = true;
      return Status::Ok();
    }
  }
  return Status::Ok();
}

}  // namespace intentnav::target
