#include "intentnav/map/lidar_integrator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "intentnav/map/cell_flags.h"

namespace intentnav::map {
namespace {

constexpr uint64_t kEmptyKey = ~uint64_t{0};

uint64_t VoxelKey(float x, float y, float z, float inv_voxel) {
  // 21 bits per axis covers +-105 km at 0.10 m voxels.
  const auto q = [inv_voxel](float v) {
    return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v * inv_voxel)) + (1 << 20)) &
           0x1fffff;
  };
  return (q(x) << 42) | (q(y) << 21) | q(z);
}

uint64_t HashKey(uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  return k;
}

}  // namespace

LidarIntegrator::LidarIntegrator(const LidarIntegratorOptions& options) : options_(options) {}

Status LidarIntegrator::Integrate(const LidarScanView& scan, const Pose3& sensor_pose,
                                  const Pose3& agent_pose, BevMap* map,
                                  LidarIntegrationStats* stats) {
  if (map == nullptr) return Status(StatusCode::kNullArgument, "map is NULL");
  if (scan.points == nullptr && scan.count > 0) {
    return Status(StatusCode::kNullArgument, "LiDAR points are NULL");
  }
  if (scan.stride_floats < 3) {
    return Status(StatusCode::kSizeMismatch, "LiDAR point stride " +
                                                 std::to_string(scan.stride_floats) +
                                                 " floats is below 3 (x, y, z)");
  }
  if (scan.count > kMaxPoints) {
    return Status(StatusCode::kSizeMismatch, "LiDAR scan of " + std::to_string(scan.count) +
                                                 " points exceeds the limit of " +
                                                 std::to_string(kMaxPoints));
  }
  if (scan.frame != PointFrame::kSensor && scan.frame != PointFrame::kWorld) {
    return Status(StatusCode::kInvalidArgument, "LiDAR point frame is neither SENSOR nor WORLD");
  }
  if (!IsFinite(sensor_pose) || !IsFinite(agent_pose)) {
    return Status(StatusCode::kNonFinite, "sensor or agent pose contains NaN or inf");
  }
  LidarIntegrationStats local;
  LidarIntegrationStats& st = stats ? *stats : local;
  st = LidarIntegrationStats{};
  st.input_points = scan.count;

  const Eigen::Matrix3f r = sensor_pose.linear().cast<float>();
  const Eigen::Vector3f origin = sensor_pose.translation().cast<float>();
  const bool transform = scan.frame == PointFrame::kSensor;
  const float agent_z = static_cast<float>(agent_pose.translation().z());
  const double heading = YawOf(agent_pose) + options_.sector_yaw_offset;
  const float hx = static_cast<float>(std::cos(heading)),
              hy = static_cast<float>(std::sin(heading));
  const bool full_circle = options_.sector >= 2.0 * M_PI;
  const float cos_half = static_cast<float>(std::cos(0.5 * std::min(options_.sector, 2.0 * M_PI)));
  const float min_r2 = static_cast<float>(options_.min_range * options_.min_range);
  const float max_r2 = static_cast<float>(options_.max_range * options_.max_range);
  const float band_min = static_cast<float>(options_.band_min);
  const float band_max = static_cast<float>(options_.band_max);

  // 1. Transform and filter: finite, near-body, range, sector, height.
  points_.clear();
  points_.reserve(scan.count);
  for (std::size_t i = 0; i < scan.count; ++i) {
    const float* p = scan.points + i * scan.stride_floats;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    Eigen::Vector3f w(p[0], p[1], p[2]);
    if (transform) w = r * w + origin;
    const Eigen::Vector3f d = w - origin;
    const float r2 = d.squaredNorm();
    if (r2 < min_r2 || r2 > max_r2) continue;
    if (!full_circle) {
      // Inside the sector iff the planar angle to the heading is <= half the sector.
      const float planar = std::sqrt(d.x() * d.x() + d.y() * d.y());
      if (d.x() * hx + d.y() * hy < planar * cos_half) continue;
    }
    const float z_rel = w.z() - agent_z;
    if (z_rel > band_max) continue;
    points_.push_back({w.x(), w.y(), w.z(), static_cast<uint8_t>(z_rel >= band_min)});
  }

  // 2. Speckle removal: voxels with fewer than speckle_min_points points are dropped.
  if (options_.speckle_min_points > 1 && !points_.empty()) {
    std::size_t capacity = 64;
    while (capacity < 2 * points_.size()) capacity <<= 1;
    voxel_keys_.assign(capacity, kEmptyKey);
    voxel_counts_.assign(capacity, 0);
    const float inv_voxel = static_cast<float>(1.0 / options_.speckle_voxel);
    auto slot = [&](uint64_t key) {
      std::size_t s = HashKey(key) & (capacity - 1);
      while (voxel_keys_[s] != kEmptyKey && voxel_keys_[s] != key) s = (s + 1) & (capacity - 1);
      return s;
    };
    for (const Point& p : points_) {
      const uint64_t key = VoxelKey(p.x, p.y, p.z, inv_voxel);
      const std::size_t s = slot(key);
      voxel_keys_[s] = key;
      ++voxel_counts_[s];
    }
    const uint32_t need = static_cast<uint32_t>(options_.speckle_min_points);
    const std::size_t before = points_.size();
    points_.erase(std::remove_if(points_.begin(), points_.end(),
                                 [&](const Point& p) {
                                   return voxel_counts_[slot(VoxelKey(p.x, p.y, p.z, inv_voxel))] <
                                          need;
                                 }),
                  points_.end());
    st.removed_speckle = before - points_.size();
  }
  st.kept_points = points_.size();

  // 3. Working window around the sensor, seeded with the current map so rays see old walls.
  const GridGeometry& geo = map->geometry();
  const double res = geo.resolution();
  const double reach = options_.max_range + 2.0 * res;
  const CellIndex lo = geo.WorldToCell(origin.x() - reach, origin.y() + reach);
  const CellIndex hi = geo.WorldToCell(origin.x() + reach, origin.y() - reach);
  const CellRect rect{lo.row, lo.col, hi.row - lo.row + 1, hi.col - lo.col + 1};
  window_.resize(rect.area());
  map->ReadFlags(rect, window_.data(), rect.cols);

  // 4. Obstacles first, so this scan's walls stop this scan's rays.
  const float inv_res = static_cast<float>(1.0 / res);
  auto cell_of = [&](float x, float y) {
    return CellIndex{static_cast<int32_t>(std::floor(-y * inv_res)) - rect.row0,
                     static_cast<int32_t>(std::floor(x * inv_res)) - rect.col0};
  };
  std::size_t obstacles = 0;
  for (const Point& p : points_) {
    if (!p.obstacle) continue;
    const CellIndex c = cell_of(p.x, p.y);
    if (c.row < 0 || c.row >= rect.rows || c.col < 0 || c.col >= rect.cols) continue;
    window_[static_cast<std::size_t>(c.row) * rect.cols + c.col] |= kOccupied | kExplored;
    ++obstacles;
  }
  st.obstacle_points = obstacles;

  // 5. One ray per bearing bin to the farthest return of the bin. Bins are narrow enough
  //    that neighbouring rays are at most one cell apart at max range.
  const int32_t nbins =
      std::max(16, static_cast<int32_t>(std::ceil(2.0 * M_PI * options_.max_range / res)));
  bin_range2_.assign(nbins, -1.0f);
  bin_cell_.resize(nbins);
  const float bins_per_rad = static_cast<float>(nbins / (2.0 * M_PI));
  for (const Point& p : points_) {
    const float dx = p.x - origin.x(), dy = p.y - origin.y();
    const float range2 = dx * dx + dy * dy;
    int32_t b =
        static_cast<int32_t>((std::atan2(dy, dx) + static_cast<float>(M_PI)) * bins_per_rad);
    b = std::min(std::max(b, 0), nbins - 1);
    if (range2 > bin_range2_[b]) {
      bin_range2_[b] = range2;
      bin_cell_[b] = cell_of(p.x, p.y);
    }
  }
  cv::Mat window(rect.rows, rect.cols, CV_8UC1, window_.data());
  const CellIndex o = cell_of(origin.x(), origin.y());
  std::size_t rays = 0;
  for (int32_t b = 0; b < nbins; ++b) {
    if (bin_range2_[b] < 0.0f) continue;
    ++rays;
    cv::LineIterator it(window, cv::Point(o.col, o.row),
                        cv::Point(bin_cell_[b].col, bin_cell_[b].row), 8);
    for (int i = 0; i < it.count; ++i, ++it) {
      uint8_t& cell = **it;
      cell |= kExplored;
      // The sensor's own cell never blocks; any other occupied cell ends the ray.
      if (i > 0 && (cell & kOccupied)) break;
    }
  }
  st.rays = rays;
  map->grid().MergeOr(rect, window_.data(), rect.cols);
  return Status::Ok();
}

}  // namespace intentnav::map
