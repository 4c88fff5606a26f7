#include "intentnav/map/depth_integrator.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "intentnav/map/cell_flags.h"

namespace intentnav::map {

namespace {

// One frame's back-projection constants; cells are relative to the working window.
struct Projection {
  float r0x, r0y, r0z;  // first column of the camera rotation
  float tx, ty, tz;     // camera position (x, y in window cells, z in metres)
  float inv_res;
  float z_drop_low, z_floor_top, z_obstacle_top;
  float cols_f, rows_f;
  int32_t cols;
  int32_t spare;  // the cell past the window's end that dropped pixels write to
};

struct RowCounts {
  int32_t valid = 0, floor = 0, obstacle = 0;
};

// x86-64 Linux with glibc (target_clones needs its ifunc) and GCC or Clang: the row pass is
// also built for AVX2 (twice the vector width) and the loader picks the build the CPU runs.
// AVX2 without FMA: every float operation is the same as in the baseline build, so the
// maps do not depend on the CPU. Not in sanitizer builds: the ifunc resolver runs while the
// loader relocates, before the sanitizer's runtime is up, and ThreadSanitizer's
// instrumentation of it crashes there.
#if defined(__x86_64__) && defined(__linux__) && defined(__GLIBC__) && \
    (defined(__GNUC__) || defined(__clang__)) && !defined(INTENTNAV_SANITIZED_BUILD)
#define INTENTNAV_ROW_PASS_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define INTENTNAV_ROW_PASS_CLONES
#endif

// Every pixel's window cell and flag for one image row, with no branches so that the
// compiler vectorises it. p_world = t + d * (a_u * R0 + b_v * R1 + R2), b = (bx, by, bz).
INTENTNAV_ROW_PASS_CLONES
RowCounts ProjectRow(const Projection& p, const float* row, const float* dir, int32_t w, float bx,
                     float by, float bz, int32_t* cell, uint8_t* flag) {
  int32_t valid = 0, floor = 0, obstacle_count = 0;
  for (int32_t u = 0; u < w; ++u) {
    const float d = row[u];
    const float a = dir[u];
    const float z = p.tz + d * (a * p.r0z + bz);
    const float gx = p.tx + d * (a * p.r0x + bx) * p.inv_res;
    const float gy = p.ty - d * (a * p.r0y + by) * p.inv_res;
    // Bitwise & (not &&): no short-circuit branches.
    const int32_t is_valid = d > 0.0f;
    const int32_t keep = is_valid & (z >= p.z_drop_low) & (z < p.z_obstacle_top) & (gx >= 0.0f) &
                         (gx < p.cols_f) & (gy >= 0.0f) & (gy < p.rows_f);
    const int32_t obstacle = z > p.z_floor_top;
    // Truncation is floor here (keep => gx, gy >= 0); dropped pixels convert 0, never an
    // out-of-range float.
    const int32_t ix = static_cast<int32_t>(keep ? gx : 0.0f);
    const int32_t iy = static_cast<int32_t>(keep ? gy : 0.0f);
    cell[u] = keep ? iy * p.cols + ix : p.spare;
    flag[u] = static_cast<uint8_t>(keep * (kExplored | obstacle * kOccupied));
    valid += is_valid;
    floor += keep & (obstacle ^ 1);
    obstacle_count += keep & obstacle;
  }
  return RowCounts{valid, floor, obstacle_count};
}

}  // namespace

DepthIntegrator::DepthIntegrator(const DepthIntegratorOptions& options)
    : options_(options), preprocessor_(options.filter) {}

Status DepthIntegrator::Integrate(const DepthImageView& image, const PinholeIntrinsics& k,
                                  const Pose3& camera_pose, const Pose3& agent_pose, BevMap* map,
                                  DepthIntegrationStats* stats) {
  INTENTNAV_RETURN_IF_ERROR(ValidateDepthImage(image, k));
  if (map == nullptr) return Status(StatusCode::kNullArgument, "map is NULL");
  if (!IsFinite(camera_pose) || !IsFinite(agent_pose)) {
    return Status(StatusCode::kNonFinite, "camera or agent pose contains NaN or inf");
  }
  DepthIntegrationStats local;
  DepthIntegrationStats& st = stats ? *stats : local;
  st = DepthIntegrationStats{};

  preprocessor_.Run(image, &depth_);
  const int32_t w = image.width, h = image.height;

  // Working window: every point lies within max_range of the camera.
  const GridGeometry& geo = map->geometry();
  const double res = geo.resolution();
  const Eigen::Vector3d cam = camera_pose.translation();
  const Eigen::Vector3d agent = agent_pose.translation();
  const double reach = options_.filter.max_range + 2.0 * res;
  const CellIndex lo =
      geo.WorldToCell(std::min(cam.x(), agent.x()) - reach, std::max(cam.y(), agent.y()) + reach);
  const CellIndex hi =
      geo.WorldToCell(std::max(cam.x(), agent.x()) + reach, std::min(cam.y(), agent.y()) - reach);
  const CellRect rect{lo.row, lo.col, hi.row - lo.row + 1, hi.col - lo.col + 1};
  window_.assign(rect.area() + 9, 0);  // + the spare and scratch cells of the pixel loop

  column_dir_.resize(w);
  for (int32_t u = 0; u < w; ++u) column_dir_[u] = static_cast<float>((u - k.cx) / k.fx);

  // p_world = t + d * (a_u * R0 + b_v * R1 + R2): the row term is hoisted out of the
  // pixel loop; cell coordinates are computed relative to the window so truncation is floor.
  const Eigen::Matrix3d r = camera_pose.linear();
  const float inv_res = static_cast<float>(1.0 / res);
  const float r0x = r(0, 0), r0y = r(1, 0), r0z = r(2, 0);
  const float tx = static_cast<float>(cam.x() * inv_res - rect.col0);
  const float ty = static_cast<float>(-cam.y() * inv_res - rect.row0);
  const float tz = static_cast<float>(cam.z());
  const HeightBands& bands = options_.bands;
  const float z_drop_low = static_cast<float>(bands.floor_height - bands.floor_band);
  const float z_floor_top = static_cast<float>(bands.floor_height + bands.floor_band);
  const float z_obstacle_top = static_cast<float>(bands.floor_height + bands.obstacle_top);
  const float cols_f = static_cast<float>(rect.cols), rows_f = static_cast<float>(rect.rows);
  // Two passes per row: the first computes every pixel's window cell and flag with no
  // branches (the compiler vectorises it), the second ORs the flags into the window. Pixels
  // that mark nothing (invalid, out of band, off the window) write 0 into the spare cell
  // past the window's end, so the second pass has no branches either.
  const int32_t spare = static_cast<int32_t>(rect.area());
  constexpr int32_t kScratch = 8;  // power of two
  const int32_t scratch = spare + 1;
  pixel_cell_.resize(w + 1);
  pixel_flag_.resize(w);
  int32_t* cell = pixel_cell_.data();
  uint8_t* flag = pixel_flag_.data();
  const float* dir = column_dir_.data();
  std::size_t valid = 0, floor_pts = 0, obstacle_pts = 0;
  const Projection proj{r0x,    r0y,     r0z,        tx,          ty,
                        tz,     inv_res, z_drop_low, z_floor_top, z_obstacle_top,
                        cols_f, rows_f,  rect.cols,  spare};
  for (int32_t v = 0; v < h; ++v) {
    const double b = (v - k.cy) / k.fy;
    const float bx = static_cast<float>(b * r(0, 1) + r(0, 2));
    const float by = static_cast<float>(b * r(1, 1) + r(1, 2));
    const float bz = static_cast<float>(b * r(2, 1) + r(2, 2));
    const float* row = depth_.data() + static_cast<std::size_t>(v) * w;
    const RowCounts counts = ProjectRow(proj, row, dir, w, bx, by, bz, cell, flag);
    // Neighbouring pixels mostly hit the same cell. ORing each pixel into memory would chain
    // every store to the next load, and a branch per change of cell mispredicts often, so
    // flags are merged per run of equal cells and written, branch-free, at the run's last
    // pixel; the other pixels write to one of kScratch cells past the window instead.
    uint8_t* win = window_.data();
    cell[w] = -1;  // ends the row's last run
    uint8_t run_flag = 0;
    for (int32_t u = 0; u < w; ++u) {
      run_flag |= flag[u];
      const bool run_ends = cell[u] != cell[u + 1];
      win[run_ends ? cell[u] : scratch + (u & (kScratch - 1))] |= run_flag;
      run_flag = run_ends ? 0 : run_flag;
    }
    valid += counts.valid;
    floor_pts += counts.floor;
    obstacle_pts += counts.obstacle;
  }
  st.valid_pixels = valid;
  st.floor_points = floor_pts;
  st.obstacle_points = obstacle_pts;

  if (options_.near_field.enabled) {
    // Field of view from the intrinsics: left edge (u = -0.5) and right edge (u = w - 0.5).
    const double left = std::atan((k.cx + 0.5) / k.fx);
    const double right = -std::atan((w - 0.5 - k.cx) / k.fx);
    const CellIndex agent_cell = geo.WorldToCell(agent.x(), agent.y());
    FillNearField(rect, agent_cell, OpticalYawOf(camera_pose), left, right, res, &st);
  }
  map->grid().MergeOr(rect, window_.data(), rect.cols);
  return Status::Ok();
}

void DepthIntegrator::FillNearField(const CellRect& rect, CellIndex agent, double camera_yaw,
                                    double left, double right, double resolution,
                                    DepthIntegrationStats* stats) {
  const NearFieldOptions& nf = options_.near_field;
  const double bin = nf.bin_width;
  const int32_t nbins = std::max(1, static_cast<int32_t>(std::ceil((left - right) / bin)));
  bins_.assign(nbins, BinHit{INT32_MAX, {}});
  const int32_t radius = static_cast<int32_t>(std::floor(nf.max_range / resolution));
  const int32_t radius2 = radius * radius;
  const int32_t ar = agent.row - rect.row0, ac = agent.col - rect.col0;
  // Nearest cell observed in this frame (floor or obstacle) per bearing bin.
  for (int32_t dr = -radius; dr <= radius; ++dr) {
    const int32_t rr = ar + dr;
    if (rr < 0 || rr >= rect.rows) continue;
    for (int32_t dc = -radius; dc <= radius; ++dc) {
      const int32_t cc = ac + dc;
      const int32_t d2 = dr * dr + dc * dc;
      if (d2 == 0 || d2 > radius2 || cc < 0 || cc >= rect.cols) continue;
      if (window_[static_cast<std::size_t>(rr) * rect.cols + cc] == 0) continue;
      const double rel = WrapAngle(std::atan2(-dr, dc) - camera_yaw);
      if (rel > left || rel < right) continue;
      const int32_t b = std::min(nbins - 1, static_cast<int32_t>((left - rel) / bin));
      if (d2 < bins_[b].dist2) bins_[b] = BinHit{d2, {rr, cc}};
    }
  }
  cv::Mat window(rect.rows, rect.cols, CV_8UC1, window_.data());
  // Fill each bin's wedge up to its nearest hit. One ray per bin leaves gaps wider than a
  // cell beyond ~1 m (3 deg * 1 m = 5 cm), so rays are spaced at most half a cell apart at
  // the hit distance.
  for (int32_t b = 0; b < nbins; ++b) {
    const BinHit& hit = bins_[b];
    if (hit.dist2 == INT32_MAX) continue;
    ++stats->near_field_bins;
    const double d = std::sqrt(static_cast<double>(hit.dist2));
    const double hi = left - b * bin, lo = std::max(right, hi - bin);
    const int rays = std::max(1, static_cast<int>(std::ceil((hi - lo) * d / 0.5)));
    for (int k = 0; k <= rays; ++k) {
      const double a = camera_yaw + hi - (hi - lo) * k / rays;
      const cv::Point end(ac + static_cast<int>(std::lround(d * std::cos(a))),
                          ar - static_cast<int>(std::lround(d * std::sin(a))));
      cv::LineIterator it(window, cv::Point(ac, ar), end, 8);
      for (int i = 0; i < it.count; ++i, ++it) **it |= kExplored;
    }
  }
}

}  // namespace intentnav::map
