#include "intentnav/sim/world/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace intentnav::sim {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
enum FaceKind { kFaceX = 0, kFaceY = 1, kFaceTop = 2, kFaceBottom = 3, kFloor = 4, kCeiling = 5 };

inline uint32_t Hash(int32_t a, int32_t b) {
  uint32_t h = static_cast<uint32_t>(a) * 0x9E3779B1u ^
               (static_cast<uint32_t>(b) + 0x7F4A7C15u) * 0x85EBCA77u;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  return h;
}

// Patterns are sampled from 64 x 64 brightness tables covering one texture period (built
// once): a table read per pixel instead of hashing and flooring.
constexpr int kTex = 64;
struct PatternTables {
  float factor[5][kTex * kTex];
  // Texture periods in units of the material's scale.
  float periods[5];
};

const PatternTables& Tables() {
  static const PatternTables tables = [] {
    PatternTables t{};
    for (int j = 0; j < kTex; ++j) {
      for (int i = 0; i < kTex; ++i) {
        const float fu = (i + 0.5f) / kTex, fv = (j + 0.5f) / kTex;
        t.factor[static_cast<int>(Pattern::kPlain)][j * kTex + i] = 1.0f;
        // Tiles: one tile per period, grout lines 5 % wide.
        t.factor[static_cast<int>(Pattern::kTiles)][j * kTex + i] =
            (fu < 0.05f || fv < 0.05f) ? 0.72f : 1.0f;
        // Planks: 4 planks per period along v, each with its own tone, dark seams.
        const int plank = static_cast<int>(fv * 4.0f);
        const float in_plank = fv * 4.0f - plank;
        t.factor[static_cast<int>(Pattern::kPlanks)][j * kTex + i] =
            in_plank < 0.04f ? 0.7f
                             : 0.88f + (0.24f / 255.0f) * static_cast<float>(Hash(plank, 17) & 255);
        // Carpet: per-texel noise.
        t.factor[static_cast<int>(Pattern::kCarpet)][j * kTex + i] =
            0.9f + (0.2f / 255.0f) * static_cast<float>(Hash(i, j) & 255);
        // Stripes: two stripes per period along u.
        t.factor[static_cast<int>(Pattern::kStripes)][j * kTex + i] = fu < 0.5f ? 0.92f : 1.06f;
      }
    }
    t.periods[0] = 1.0f;
    t.periods[1] = 1.0f;
    t.periods[2] = 4.0f;  // 4 planks of `scale` width
    t.periods[3] = 0.0f;  // carpet: fixed 1/60 m texels (see Resolve)
    t.periods[4] = 1.0f;
    return t;
  }();
  return tables;
}

// Brightness factor at in-plane coordinates (u, v); `inv` maps metres to table periods.
inline float PatternFactor(Pattern pattern, float inv, float u, float v) {
  if (pattern == Pattern::kPlain) return 1.0f;
  const int i = static_cast<int>(u * inv) & (kTex - 1);
  const int j = static_cast<int>(v * inv) & (kTex - 1);
  return Tables().factor[static_cast<int>(pattern)][j * kTex + i];
}

// Lambert with ambient under a fixed light, per face kind and ray direction sign, so faces
// of different orientation are told apart.
inline float Lambert(int face_kind, float dx, float dy) {
  constexpr float lx = 0.35f / 1.0f, ly = 0.55f, lz = 0.76f;  // ~unit vector
  switch (face_kind) {
    case kFaceX:
      return 0.6f + 0.4f * std::max(0.0f, dx > 0 ? -lx : lx);
    case kFaceY:
      return 0.6f + 0.4f * std::max(0.0f, dy > 0 ? -ly : ly);
    case kFaceTop:
    case kFloor:
      return 0.6f + 0.4f * lz;
    default:
      return 0.6f;
  }
}

}  // namespace

int16_t RegionMap::RegionAt(double x, double y) const {
  if (width <= 0 || height <= 0) return -1;
  const int32_t c = static_cast<int32_t>(std::floor((x - x0) / resolution));
  const int32_t r = static_cast<int32_t>(std::floor((y - y0) / resolution));
  if (c < 0 || r < 0 || c >= width || r >= height) return -1;
  return region[static_cast<std::size_t>(r) * width + c];
}

SceneRenderer::SceneRenderer(const BoxScene& scene, std::vector<BoxAppearance> appearance,
                             RegionMap regions)
    : scene_(scene), appearance_(std::move(appearance)), regions_(std::move(regions)) {
  appearance_.resize(scene_.boxes().size());
  for (const BoxAppearance& a : appearance_) box_material_.push_back(Resolve(a.material));
  for (const Material& m : regions_.floor) floor_material_.push_back(Resolve(m));
  for (const Material& m : regions_.wall) wall_material_.push_back(Resolve(m));
  default_floor_ = Resolve(regions_.default_floor);
  default_wall_ = Resolve(regions_.default_wall);
  ceiling_ = Resolve(regions_.ceiling);
  region_inv_res_ = static_cast<float>(1.0 / regions_.resolution);
  BuildGrid();
}

SceneRenderer::Resolved SceneRenderer::Resolve(const Material& m) {
  // Texels per metre: the table spans `periods` scales (carpet: 60 texels per metre).
  const float period = Tables().periods[static_cast<int>(m.pattern)];
  const float texels_per_metre =
      m.pattern == Pattern::kCarpet ? 60.0f : kTex / (period * std::max(0.02f, m.scale));
  return Resolved{m.rgb, m.pattern, texels_per_metre};
}

const SceneRenderer::Resolved& SceneRenderer::RegionMaterial(
    const std::vector<Resolved>& per_region, const Resolved& fallback, float x, float y) const {
  const float fx = (x - static_cast<float>(regions_.x0)) * region_inv_res_;
  const float fy = (y - static_cast<float>(regions_.y0)) * region_inv_res_;
  if (!(fx >= 0.0f && fy >= 0.0f)) return fallback;
  const int32_t c = static_cast<int32_t>(fx), r = static_cast<int32_t>(fy);
  if (c >= regions_.width || r >= regions_.height) return fallback;
  const int16_t id = regions_.region[static_cast<std::size_t>(r) * regions_.width + c];
  return id >= 0 && static_cast<std::size_t>(id) < per_region.size() ? per_region[id] : fallback;
}

void SceneRenderer::BuildGrid() {
  const auto& boxes = scene_.boxes();
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  if (!boxes.empty()) {
    x0 = y0 = std::numeric_limits<double>::max();
    x1 = y1 = std::numeric_limits<double>::lowest();
    for (const Box& b : boxes) {
      x0 = std::min(x0, b.min.x());
      y0 = std::min(y0, b.min.y());
      x1 = std::max(x1, b.max.x());
      y1 = std::max(y1, b.max.y());
    }
  }
  grid_x0_ = x0 - grid_cell_;
  grid_y0_ = y0 - grid_cell_;
  grid_w_ = static_cast<int32_t>(std::ceil((x1 - grid_x0_) / grid_cell_)) + 1;
  grid_h_ = static_cast<int32_t>(std::ceil((y1 - grid_y0_) / grid_cell_)) + 1;
  grid_.assign(static_cast<std::size_t>(grid_w_) * grid_h_, {});
  for (int32_t i = 0; i < static_cast<int32_t>(boxes.size()); ++i) {
    const Box& b = boxes[i];
    const int32_t c0 = static_cast<int32_t>(std::floor((b.min.x() - grid_x0_) / grid_cell_));
    const int32_t c1 = static_cast<int32_t>(std::floor((b.max.x() - grid_x0_) / grid_cell_));
    const int32_t r0 = static_cast<int32_t>(std::floor((b.min.y() - grid_y0_) / grid_cell_));
    const int32_t r1 = static_cast<int32_t>(std::floor((b.max.y() - grid_y0_) / grid_cell_));
    for (int32_t r = r0; r <= r1; ++r) {
      for (int32_t c = c0; c <= c1; ++c)
        grid_[static_cast<std::size_t>(r) * grid_w_ + c].push_back(i);
    }
  }
  seen_.assign(boxes.size(), -1);
}

void SceneRenderer::CollectSegments(double ox, double oy, double dx, double dy, int32_t stamp) {
  segments_.clear();
  const auto& boxes = scene_.boxes();
  const double ceiling = scene_.ceiling_height();
  // Amanatides-Woo traversal of the 2-D grid.
  double gx = (ox - grid_x0_) / grid_cell_, gy = (oy - grid_y0_) / grid_cell_;
  int32_t cx = static_cast<int32_t>(std::floor(gx)), cy = static_cast<int32_t>(std::floor(gy));
  const int32_t sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inv_dx = dx != 0 ? 1.0 / std::fabs(dx) : 1e30,
               inv_dy = dy != 0 ? 1.0 / std::fabs(dy) : 1e30;
  double t_max_x = ((dx > 0 ? (cx + 1 - gx) : (gx - cx)) * grid_cell_) * inv_dx;
  double t_max_y = ((dy > 0 ? (cy + 1 - gy) : (gy - cy)) * grid_cell_) * inv_dy;
  const double t_dx = grid_cell_ * inv_dx, t_dy = grid_cell_ * inv_dy;
  double t_cell = 0.0;
  float nearest_wall = kInf;
  constexpr double kMaxRange = 60.0;
  while (t_cell < kMaxRange && t_cell < nearest_wall) {
    if (cx >= 0 && cy >= 0 && cx < grid_w_ && cy < grid_h_) {
      for (int32_t i : grid_[static_cast<std::size_t>(cy) * grid_w_ + cx]) {
        if (seen_[i] == stamp) continue;
        seen_[i] = stamp;
        const Box& b = boxes[i];
        // 2-D slab test.
        double t0 = 0.0, t1 = 1e30;
        uint8_t face = 0;
        const double o[2] = {ox, oy}, d[2] = {dx, dy};
        bool miss = false;
        for (int a = 0; a < 2 && !miss; ++a) {
          if (std::fabs(d[a]) < 1e-12) {
            if (o[a] < b.min[a] || o[a] > b.max[a]) miss = true;
            continue;
          }
          double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          if (ta > t0) {
            t0 = ta;
            face = static_cast<uint8_t>(a);
          }
          t1 = std::min(t1, tb);
          if (t0 > t1) miss = true;
        }
        if (miss || t1 <= 0.0) continue;
        segments_.push_back({static_cast<float>(t0), static_cast<float>(t1), i, face});
        if (b.min.z() <= 1e-6 && b.max.z() >= ceiling - 1e-6) {
          nearest_wall = std::min(nearest_wall, static_cast<float>(t0));
        }
      }
    } else if ((cx < 0 && sx < 0) || (cy < 0 && sy < 0) || (cx >= grid_w_ && sx > 0) ||
               (cy >= grid_h_ && sy > 0)) {
      break;  // left the grid for good
    }
    if (t_max_x < t_max_y) {
      t_cell = t_max_x;
      t_max_x += t_dx;
      cx += sx;
    } else {
      t_cell = t_max_y;
      t_max_y += t_dy;
      cy += sy;
    }
  }
  std::sort(segments_.begin(), segments_.end(),
            [](const Segment& a, const Segment& b) { return a.r_in < b.r_in; });
}

// Inlined into the pixel loop: it runs for every pixel of every frame.
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void
SceneRenderer::Shade(int32_t box, int face_kind, float x, float y, float z, float dx, float dy,
                     WallCache* cache, uint8_t* rgb) const {
  const Resolved* m;
  const bool vertical = face_kind == kFaceX || face_kind == kFaceY;
  if (cache != nullptr && vertical && cache->box == box) {
    m = cache->material;  // a vertical face in one column: same (x, y) on every row
  } else if (face_kind == kFloor) {
    m = &RegionMaterial(floor_material_, default_floor_, x, y);
  } else if (face_kind == kCeiling) {
    m = &ceiling_;
  } else if (appearance_[box].painted_by_room) {
    // Structure: painted in the colour of the room it faces.
    m = &RegionMaterial(wall_material_, default_wall_, x - 0.08f * dx, y - 0.08f * dy);
    if (cache != nullptr && vertical) *cache = WallCache{box, m};
  } else {
    m = &box_material_[box];
  }
  float u = x, v = y;
  if (face_kind == kFaceX) {
    u = y;
    v = z;
  } else if (face_kind == kFaceY) {
    v = z;
  }
  // Brightness in 8.8 fixed point: one float conversion per pixel, integer channels.
  const int32_t f = static_cast<int32_t>(256.0f * Lambert(face_kind, dx, dy) *
                                         PatternFactor(m->pattern, m->inv_scale, u, v));
  const int32_t r = (m->rgb[0] * f) >> 8, g = (m->rgb[1] * f) >> 8, b = (m->rgb[2] * f) >> 8;
  rgb[0] = static_cast<uint8_t>(r > 255 ? 255 : r);
  rgb[1] = static_cast<uint8_t>(g > 255 ? 255 : g);
  rgb[2] = static_cast<uint8_t>(b > 255 ? 255 : b);
}

void SceneRenderer::Render(const Pose3& camera_pose, const map::PinholeIntrinsics& k, int32_t width,
                           int32_t height, const DepthClip& clip, RenderedFrame* out) {
  out->width = width;
  out->height = height;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  out->rgb.resize(3 * n);
  out->depth.resize(n);
  out->instance.resize(n);
  out->category.resize(n);
  const Eigen::Matrix3d r = camera_pose.linear();
  const bool level = std::fabs(r(2, 0)) < 1e-9 && std::fabs(r(2, 2)) < 1e-9;
  if (!level) {
    RenderGeneric(camera_pose, k, clip, out);
    return;
  }
  const Eigen::Vector3d o = camera_pose.translation();
  const double H = o.z(), C = scene_.ceiling_height();
  const Eigen::Vector2d fwd(r(0, 2), r(1, 2)), right(r(0, 0), r(1, 0));
  const auto& boxes = scene_.boxes();
  const float min_d = static_cast<float>(clip.min_depth),
              max_d = static_cast<float>(clip.max_depth);
  // Columns are processed in blocks so that the per-row writes stay contiguous in memory.
  constexpr int32_t kBlock = 16;
  column_hits_.resize(static_cast<std::size_t>(kBlock) * height);
  // Raw pointers in the pixel loop: vector indexing showed up in instruction counts.
  uint8_t* const out_rgb = out->rgb.data();
  float* const out_depth = out->depth.data();
  int32_t* const out_instance = out->instance.data();
  int32_t* const out_category = out->category.data();
  const Box* const box_data = boxes.data();
  const BoxAppearance* const look = appearance_.data();
  if (column_segments_.size() < static_cast<std::size_t>(kBlock)) column_segments_.resize(kBlock);
  seen_.resize(boxes.size(), -1);
  for (int32_t u0 = 0; u0 < width; u0 += kBlock) {
    const int32_t n_cols = std::min(kBlock, width - u0);
    float dxs[kBlock], dys[kBlock], norms[kBlock], inv_norms[kBlock];
    WallCache caches[kBlock];
    const Segment* seg_begin[kBlock];
    const Segment* seg_end[kBlock];
    for (int32_t j = 0; j < n_cols; ++j) {
      const double a = (u0 + j - k.cx) / k.fx;
      const double norm = std::sqrt(1.0 + a * a);
      const Eigen::Vector2d d = (fwd + a * right) / norm;
      dxs[j] = static_cast<float>(d.x());
      dys[j] = static_cast<float>(d.y());
      norms[j] = static_cast<float>(norm);
      inv_norms[j] = static_cast<float>(1.0 / norm);
      if (stamp_ == INT32_MAX) {
        stamp_ = 0;
        std::fill(seen_.begin(), seen_.end(), -1);
      }
      CollectSegments(o.x(), o.y(), d.x(), d.y(), stamp_++);
      column_segments_[j].swap(segments_);
      seg_begin[j] = column_segments_[j].data();
      seg_end[j] = seg_begin[j] + column_segments_[j].size();
    }
    // Per column, rasterise the segments into a per-row depth buffer: each segment's front,
    // top and bottom faces cover contiguous row ranges, so a column costs O(rows + covered
    // rows) instead of O(rows x segments).
    for (int32_t j = 0; j < n_cols; ++j) {
      ColumnHit* col = column_hits_.data() + static_cast<std::size_t>(j) * height;
      const double norm = norms[j];
      for (int32_t v = 0; v < height; ++v) {
        const double s_v = (v - k.cy) / k.fy;
        ColumnHit& h = col[v];
        h.box = -1;
        if (s_v > 0 && H > 0) {
          h.r = static_cast<float>(H * norm / s_v);
          h.kind = kFloor;
        } else if (s_v < 0 && H < C) {
          h.r = static_cast<float>((H - C) * norm / s_v);
          h.kind = kCeiling;
        } else {
          h.r = kInf;
          h.kind = -1;
        }
      }
      // Row of the ray whose height at range r is z: v = cy + fy * norm * (H - z) / r.
      const double a = k.fy * norm;
      auto row_of = [&](double z, double r) { return k.cy + a * (H - z) / r; };
      auto clamp_rows = [&](double lo, double hi, int32_t* v0, int32_t* v1) {
        *v0 = static_cast<int32_t>(std::max(0.0, std::ceil(lo - 1e-9)));
        *v1 =
            static_cast<int32_t>(std::min(static_cast<double>(height - 1), std::floor(hi + 1e-9)));
      };
      for (const Segment* sp = seg_begin[j]; sp != seg_end[j]; ++sp) {
        const Segment& s = *sp;
        const Box& b = box_data[s.box];
        const double z0 = b.min.z(), z1 = b.max.z();
        int32_t v0, v1;
        if (s.r_in > 0.0f) {
          // Front face at r_in: heights z0..z1.
          clamp_rows(row_of(z1, s.r_in), row_of(z0, s.r_in), &v0, &v1);
          for (int32_t v = v0; v <= v1; ++v) {
            if (s.r_in < col[v].r) col[v] = ColumnHit{s.r_in, static_cast<int16_t>(s.face), s.box};
          }
        }
        if (z1 < H) {
          // Top face seen from above: rows whose ray drops to z1 between r_in and r_out.
          clamp_rows(row_of(z1, s.r_out), s.r_in > 0.0f ? row_of(z1, s.r_in) : height, &v0, &v1);
          for (int32_t v = v0; v <= v1; ++v) {
            const double kk = (v - k.cy) / a;  // = s_v / norm
            if (kk <= 0) continue;
            const float r = static_cast<float>((H - z1) / kk);
            if (r >= s.r_in && r <= s.r_out && r < col[v].r) col[v] = ColumnHit{r, kFaceTop, s.box};
          }
        }
        if (z0 > H) {
          // Bottom face seen from below.
          clamp_rows(s.r_in > 0.0f ? row_of(z0, s.r_in) : -1.0, row_of(z0, s.r_out), &v0, &v1);
          for (int32_t v = v0; v <= v1; ++v) {
            const double kk = (v - k.cy) / a;
            if (kk >= 0) continue;
            const float r = static_cast<float>((H - z0) / kk);
            if (r >= s.r_in && r <= s.r_out && r < col[v].r)
              col[v] = ColumnHit{r, kFaceBottom, s.box};
          }
        }
      }
    }
    for (int32_t v = 0; v < height; ++v) {
      const double s_v = (v - k.cy) / k.fy;
      for (int32_t j = 0; j < n_cols; ++j) {
        const ColumnHit& h = column_hits_[static_cast<std::size_t>(j) * height + v];
        const float best = h.r;
        const int kind = h.kind;
        const int32_t box = h.box;
        const double kk = s_v * inv_norms[j];
        const std::size_t idx = static_cast<std::size_t>(v) * width + u0 + j;
        uint8_t* rgb = out_rgb + 3 * idx;
        if (kind < 0) {
          out_depth[idx] = max_d;
          out_instance[idx] = out_category[idx] = 0;
          rgb[0] = rgb[1] = rgb[2] = 0;
          continue;
        }
        out_depth[idx] = std::min(max_d, std::max(min_d, best * inv_norms[j]));
        const bool object = box >= 0;
        out_instance[idx] = object ? look[box].instance_id : 0;
        out_category[idx] = object ? look[box].category_id : 0;
        Shade(box, kind, static_cast<float>(o.x()) + dxs[j] * best,
              static_cast<float>(o.y()) + dys[j] * best, static_cast<float>(H - kk * best), dxs[j],
              dys[j], &caches[j], rgb);
      }
    }
  }
}

void SceneRenderer::RenderGeneric(const Pose3& camera_pose, const map::PinholeIntrinsics& k,
                                  const DepthClip& clip, RenderedFrame* out) const {
  const Eigen::Matrix3d r = camera_pose.linear();
  const Eigen::Vector3d o = camera_pose.translation();
  const double C = scene_.ceiling_height();
  const auto& boxes = scene_.boxes();
  for (int32_t v = 0; v < out->height; ++v) {
    for (int32_t u = 0; u < out->width; ++u) {
      const Eigen::Vector3d ray_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d dir = r * ray_cam;  // z-depth t <-> point o + t * dir
      double best = 1e30;
      int kind = -1, box = -1;
      if (dir.z() < 0 && o.z() > 0) {
        best = -o.z() / dir.z();
        kind = kFloor;
      } else if (dir.z() > 0 && o.z() < C) {
        best = (C - o.z()) / dir.z();
        kind = kCeiling;
      }
      for (int32_t i = 0; i < static_cast<int32_t>(boxes.size()); ++i) {
        const Box& b = boxes[i];
        double t0 = 0.0, t1 = 1e30;
        int face = 0;
        bool miss = false;
        for (int a = 0; a < 3 && !miss; ++a) {
          if (std::fabs(dir[a]) < 1e-12) {
            if (o[a] < b.min[a] || o[a] > b.max[a]) miss = true;
            continue;
          }
          double ta = (b.min[a] - o[a]) / dir[a], tb = (b.max[a] - o[a]) / dir[a];
          if (ta > tb) std::swap(ta, tb);
          if (ta > t0) {
            t0 = ta;
            face = a == 2 ? (dir.z() < 0 ? kFaceTop : kFaceBottom) : a;
          }
          t1 = std::min(t1, tb);
          if (t0 > t1) miss = true;
        }
        if (!miss && t0 > 1e-9 && t0 < best) {
          best = t0;
          kind = face;
          box = i;
        }
      }
      const std::size_t idx = static_cast<std::size_t>(v) * out->width + u;
      if (kind < 0) {
        out->depth[idx] = static_cast<float>(clip.max_depth);
        out->instance[idx] = out->category[idx] = 0;
        out->rgb[3 * idx] = out->rgb[3 * idx + 1] = out->rgb[3 * idx + 2] = 0;
        continue;
      }
      out->depth[idx] =
          static_cast<float>(std::min(clip.max_depth, std::max(clip.min_depth, best)));
      out->instance[idx] = box >= 0 ? appearance_[box].instance_id : 0;
      out->category[idx] = box >= 0 ? appearance_[box].category_id : 0;
      const Eigen::Vector3d p = o + best * dir;
      const Eigen::Vector2d d2 = dir.head<2>().normalized();
      Shade(box, kind, static_cast<float>(p.x()), static_cast<float>(p.y()),
            static_cast<float>(p.z()), static_cast<float>(d2.x()), static_cast<float>(d2.y()),
            nullptr, &out->rgb[3 * idx]);
    }
  }
}

}  // namespace intentnav::sim
