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

// Everything Integrate rejects before touching the map, so an error leaves it unchanged.
Status CheckScan(const LidarScanView& scan, const Pose3& sensor_pose, const Pose3& agent_pose) {
  if (scan.points == nullptr && scan.count > 0) {
    return Status(StatusCode::kNullArgument, "LiDAR points are NULL");
  }
  if (scan.stride_floats < 3) {
    return Status(StatusCode::kSizeMismatch, "LiDAR point stride " +
                                                 std::to_string(scan.stride_floats) +
                                                 " floats is below 3 (x, y, z)");
  }
  if (scan.count > LidarIntegrator::kMaxPoints) {
    return Status(StatusCode::kSizeMismatch, "LiDAR scan of " + std::to_string(scan.count) +
                                                 " points exceeds the limit of " +
                                                 std::to_string(LidarIntegrator::kMaxPoints));
  }
  if (scan.frame != PointFrame::kSensor && scan.frame != PointFrame::kWorld) {
    return Status(StatusCode::kInvalidArgument, "LiDAR point frame is neither SENSOR nor WORLD");
  }
  if (!IsFinite(sensor_pose) || !IsFinite(agent_pose)) {
    return Status(StatusCode::kNonFinite, "sensor or agent pose contains NaN or inf");
  }
  return Status::Ok();
}

// The working window's cell of a world point (floor of the map's cell grid, window-relative).
CellIndex WindowCell(float x, float y, float inv_res, const CellRect& rect) {
  return CellIndex{static_cast<int32_t>(std::floor(-y * inv_res)) - rect.row0,
                   static_cast<int32_t>(std::floor(x * inv_res)) - rect.col0};
}

}  // namespace

LidarIntegrator::LidarIntegrator(const LidarIntegratorOptions& options) : options_(options) {}

Status LidarIntegrator::Integrate(const LidarScanView& scan, const Pose3& sensor_pose,
                                  const Pose3& agent_pose, BevMap* map,
                                  LidarIntegrationStats* stats) {
  if (map == nullptr) return Status(StatusCode::kNullArgument, "map is NULL");
  INTENTNAV_RETURN_IF_ERROR(CheckScan(scan, sensor_pose, agent_pose));
  LidarIntegrationStats local;
  LidarIntegrationStats& st = stats ? *stats : local;
  st = LidarIntegrationStats{};
  st.input_points = scan.count;

  const Eigen::Vector3f origin = sensor_pose.translation().cast<float>();
  FilterPoints(scan, sensor_pose, agent_pose);
  st.removed_speckle = RemoveSpeckle();
  st.kept_points = points_.size();

  const double res = map->geometry().resolution();
  const CellRect rect = ReadWindow(*map, origin);
  const float inv_res = static_cast<float>(1.0 / res);
  st.obstacle_points = MarkObstacles(rect, inv_res);
  const int32_t nbins =
      std::max(16, static_cast<int32_t>(std::ceil(2.0 * M_PI * options_.max_range / res)));
  BinFarthestReturns(origin, rect, inv_res, nbins);
  st.rays = CastRays(rect, WindowCell(origin.x(), origin.y(), inv_res, rect));
  map->grid().MergeOr(rect, window_.data(), rect.cols);
  return Status::Ok();
}

// Only returns that say something about the floor plan count: finite, outside the body,
// within range, inside the camera-facing sector and below the top of the obstacle band.
// points_ gets them in the world frame, flagged as obstacles when inside the band.
void LidarIntegrator::FilterPoints(const LidarScanView& scan, const Pose3& sensor_pose,
                                   const Pose3& agent_pose) {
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
}

// Isolated returns (dust, multipath) would become phantom obstacles and ray ends: points in
// voxels with fewer than speckle_min_points points are dropped. Returns how many.
std::size_t LidarIntegrator::RemoveSpeckle() {
  if (options_.speckle_min_points <= 1 || points_.empty()) return 0;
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
  return before - points_.size();
}

// Rays must see the walls of earlier scans too: window_ gets the map's cells within reach of
// the sensor (max_range plus two cells). Returns the window's rectangle.
CellRect LidarIntegrator::ReadWindow(const BevMap& map, const Eigen::Vector3f& origin) {
  const GridGeometry& geo = map.geometry();
  const double res = geo.resolution();
  const double reach = options_.max_range + 2.0 * res;
  const CellIndex lo = geo.WorldToCell(origin.x() - reach, origin.y() + reach);
  const CellIndex hi = geo.WorldToCell(origin.x() + reach, origin.y() - reach);
  const CellRect rect{lo.row, lo.col, hi.row - lo.row + 1, hi.col - lo.col + 1};
  window_.resize(rect.area());
  map.ReadFlags(rect, window_.data(), rect.cols);
  return rect;
}

// Obstacles go in before any ray, so this scan's walls stop this scan's rays. Returns the
// obstacle points inside the window.
std::size_t LidarIntegrator::MarkObstacles(const CellRect& rect, float inv_res) {
  std::size_t obstacles = 0;
  for (const Point& p : points_) {
    if (!p.obstacle) continue;
    const CellIndex c = WindowCell(p.x, p.y, inv_res, rect);
    if (c.row < 0 || c.row >= rect.rows || c.col < 0 || c.col >= rect.cols) continue;
    window_[static_cast<std::size_t>(c.row) * rect.cols + c.col] |= kOccupied | kExplored;
    ++obstacles;
  }
  return obstacles;
}

// One ray per bearing bin is enough and much cheaper than one per point: bin_cell_ gets the
// farthest return of each bin (bin_range2_ < 0: none). Bins are narrow enough that
// neighbouring rays are at most one cell apart at max range.
void LidarIntegrator::BinFarthestReturns(const Eigen::Vector3f& origin, const CellRect& rect,
                                         float inv_res, int32_t nbins) {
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
      bin_cell_[b] = WindowCell(p.x, p.y, inv_res, rect);
    }
  }
}

// The cells a ray crosses were seen free: each bin's ray marks them explored up to its return
// or the first occupied cell, so free space never leaks through walls. Returns the rays cast.
std::size_t LidarIntegrator::CastRays(const CellRect& rect, const CellIndex& origin_cell) {
  cv::Mat window(rect.rows, rect.cols, CV_8UC1, window_.data());
  std::size_t rays = 0;
  for (std::size_t b = 0; b < bin_range2_.size(); ++b) {
    if (bin_range2_[b] < 0.0f) continue;
    ++rays;
    cv::LineIterator it(window, cv::Point(origin_cell.col, origin_cell.row),
                        cv::Point(bin_cell_[b].col, bin_cell_[b].row), 8);
    for (int i = 0; i < it.count; ++i, ++it) {
      uint8_t& cell = **it;
      cell |= kExplored;
      // The sensor's own cell never blocks; any other occupied cell ends the ray.
      if (i > 0 && (cell & kOccupied)) break;
    }
  }
  return rays;
}

}  // namespace intentnav::map
