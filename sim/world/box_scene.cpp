#include "intentnav/sim/world/box_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace intentnav::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab test; returns the entry distance (> 1e-9) or +inf.
double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d, const Box& b) {
  double t0 = 0.0, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    double ta = (b.min[a] - o[a]) * inv_d[a];
    double tb = (b.max[a] - o[a]) * inv_d[a];
    if (std::isnan(ta) || std::isnan(tb)) {
      // Ray parallel to the slab and on its boundary plane: treat as outside.
      if (o[a] < b.min[a] || o[a] > b.max[a]) return kInf;
      continue;
    }
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0 > 1e-9 ? t0 : kInf;
}

}  // namespace

void BoxScene::AddBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, std::string label) {
  boxes_.push_back({min.cwiseMin(max), min.cwiseMax(max), std::move(label)});
}

void BoxScene::AddWall(double x0, double y0, double x1, double y1, double thickness,
                       double height) {
  const double h = 0.5 * thickness;
  if (x0 == x1) {
    AddBox({x0 - h, std::min(y0, y1), 0.0}, {x0 + h, std::max(y0, y1), height}, "wall");
  } else {
    AddBox({std::min(x0, x1), y0 - h, 0.0}, {std::max(x0, x1), y0 + h, height}, "wall");
  }
}

double BoxScene::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  const Eigen::Vector3d inv_d = d.cwiseInverse();
  double best = kInf;
  if (d.z() < 0.0 && o.z() > 0.0) best = -o.z() / d.z();
  if (d.z() > 0.0 && o.z() < ceiling_) best = (ceiling_ - o.z()) / d.z();
  for (const Box& b : boxes_) best = std::min(best, RayBox(o, inv_d, b));
  return best;
}

bool BoxScene::Inside(const Eigen::Vector3d& p) const {
  for (const Box& b : boxes_) {
    if ((p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all()) return true;
  }
  return false;
}

void BoxScene::RenderDepth(const Pose3& camera_pose, const map::PinholeIntrinsics& k, int32_t width,
                           int32_t height, double max_range, std::vector<float>* depth) const {
  depth->assign(static_cast<std::size_t>(width) * height, 0.0f);
  const Eigen::Matrix3d r = camera_pose.linear();
  const Eigen::Vector3d o = camera_pose.translation();
  for (int32_t v = 0; v < height; ++v) {
    for (int32_t u = 0; u < width; ++u) {
      const Eigen::Vector3d ray_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double norm = ray_cam.norm();
      const Eigen::Vector3d dir = r * (ray_cam / norm);
      const double t = Cast(o, dir);
      const double z = t / norm;  // z-depth along the optical axis
      if (std::isfinite(t) && z <= max_range) (*depth)[v * width + u] = static_cast<float>(z);
    }
  }
}

void BoxScene::RenderLidar(const Pose3& sensor_pose, const LidarModel& m,
                           std::vector<float>* points) const {
  points->clear();
  const Eigen::Matrix3d r = sensor_pose.linear();
  const Eigen::Vector3d o = sensor_pose.translation();
  for (int32_t c = 0; c < m.channels; ++c) {
    const double el = m.channels == 1 ? m.min_elevation
                                      : m.min_elevation + (m.max_elevation - m.min_elevation) * c /
                                                              (m.channels - 1);
    for (int32_t a = 0; a < m.azimuth_steps; ++a) {
      const double az = -M_PI + 2.0 * M_PI * a / m.azimuth_steps;
      const Eigen::Vector3d dir_s(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                  std::sin(el));
      const double t = Cast(o, r * dir_s);
      if (!std::isfinite(t) || t > m.max_range) continue;
      const Eigen::Vector3d p = dir_s * t;
      points->push_back(static_cast<float>(p.x()));
      points->push_back(static_cast<float>(p.y()));
      points->push_back(static_cast<float>(p.z()));
    }
  }
}

BoxScene MakeApartmentScene() {
  BoxScene s;
  // Outer shell: x in [-4, 10], y in [-4, 5].
  s.AddWall(-4, -4, 10, -4);
  s.AddWall(-4, 5, 10, 5);
  s.AddWall(-4, -4, -4, 5);
  s.AddWall(10, -4, 10, 5);
  // Living room [-4, 3] x [-4, 1.5]; wall at y = 1.5 with a 1 m door at x in [0, 1].
  s.AddWall(-4, 1.5, 0, 1.5);
  s.AddWall(1, 1.5, 3, 1.5);
  // Wall x = 3 between living room and kitchen, door at y in [-1, 0].
  s.AddWall(3, -4, 3, -1);
  s.AddWall(3, 0, 3, 1.5);
  // Corridor y in [1.5, 2.5] to the east; bedrooms north of it (wall y = 2.5, doors).
  s.AddWall(-4, 2.5, -1.5, 2.5);
  s.AddWall(-0.5, 2.5, 4.5, 2.5);
  s.AddWall(5.5, 2.5, 10, 2.5);
  s.AddWall(2, 2.5, 2, 5);     // bedroom 1 | bedroom 2
  s.AddWall(3, 1.5, 10, 1.5);  // kitchen north wall
  s.AddWall(6.5, -4, 6.5, 0);  // kitchen | bathroom, doorway y in [0, 1.5] open
  // Furniture. A table with thin legs (0.04 m) and a top at 0.72-0.76 m.
  const auto table = [&s](double x, double y, double lx, double ly) {
    s.AddBox({x, y, 0.72}, {x + lx, y + ly, 0.76}, "table");
    for (double dx : {0.0, lx - 0.04}) {
      for (double dy : {0.0, ly - 0.04})
        s.AddBox({x + dx, y + dy, 0.0}, {x + dx + 0.04, y + dy + 0.04, 0.72}, "table_leg");
    }
  };
  table(-2.5, -2.8, 1.2, 0.8);
  table(4.2, -3.2, 1.0, 0.9);
  s.AddBox({-3.9, -0.2, 0.0}, {-3.0, 1.4, 0.45}, "sofa");
  s.AddBox({-3.9, 3.0, 0.0}, {-2.0, 4.9, 0.55}, "bed");
  s.AddBox({7.0, 3.5, 0.0}, {8.9, 4.9, 0.55}, "bed");
  s.AddBox({9.4, -3.9, 0.0}, {9.9, -2.0, 2.0}, "cabinet");
  s.AddBox({7.5, -3.9, 0.0}, {8.2, -3.3, 0.45}, "toilet");
  s.AddBox({1.8, -3.9, 0.0}, {2.9, -3.4, 0.9}, "tv_stand");
  return s;
}

}  // namespace intentnav::sim
