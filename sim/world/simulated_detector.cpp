#include "intentnav/sim/world/simulated_detector.h"

#include <algorithm>
#include <cmath>

#include "intentnav/sim/world/sensor_noise.h"

namespace intentnav::sim {
namespace {

struct InstanceStats {
  int32_t pixels = 0;
  int32_t category = 0;
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::vector<float> depths;  // valid (> 0) depths
};

// Uniform index in [0, n), n > 0.
std::size_t UniformIndex(std::mt19937* rng, std::size_t n) {
  const auto i = static_cast<std::size_t>(UniformDraw(rng) * static_cast<double>(n));
  return std::min(i, n - 1);
}

double Clamp01(double c) { return std::clamp(c, 0.0, 1.0); }

std::string MaybeAlias(const std::string& label, const DetectorOptions& options,
                       std::mt19937* rng) {
  const double u = UniformDraw(rng);
  const auto it = options.aliases.find(label);
  return it != options.aliases.end() && u < options.alias_rate ? it->second : label;
}

Detection MakeBoxAndMask(const RenderedFrame& frame, int32_t id, const InstanceStats& s) {
  Detection d;
  d.x0 = s.x0;
  d.y0 = s.y0;
  d.x1 = s.x1;
  d.y1 = s.y1;
  d.mask.assign(static_cast<std::size_t>(d.width()) * d.height(), 0);
  for (int32_t v = s.y0; v < s.y1; ++v) {
    for (int32_t u = s.x0; u < s.x1; ++u) {
      if (frame.instance[static_cast<std::size_t>(v) * frame.width + u] == id) {
        d.mask[static_cast<std::size_t>(v - s.y0) * d.width() + (u - s.x0)] = 1;
      }
    }
  }
  return d;
}

}  // namespace

bool Detection::InMask(int32_t u, int32_t v) const {
  if (u < x0 || u >= x1 || v < y0 || v >= y1) return false;
  return mask[static_cast<std::size_t>(v - y0) * width() + (u - x0)] != 0;
}

int32_t Detection::MaskPixels() const {
  return static_cast<int32_t>(std::count(mask.begin(), mask.end(), uint8_t{1}));
}

std::map<std::string, std::string> DefaultLabelAliases() {
  return {{"sofa", "couch"}, {"plant", "potted_plant"}, {"tv_monitor", "tv"}};
}

std::vector<std::vector<std::string>> DefaultConfusableGroups() {
  return {{"chair", "stool", "seating", "bench"},
          {"sofa", "seating"},
          {"table", "desk", "counter"},
          {"cabinet", "chest_of_drawers"}};
}

double DetectionConfidenceMean(const DetectorOptions& options, int32_t pixels, double depth) {
  const double fill = options.conf_pixel_saturation > 0.0
                          ? std::min(1.0, pixels / options.conf_pixel_saturation)
                          : 1.0;
  return options.conf_base + options.conf_pixel_gain * fill - options.conf_distance_slope * depth;
}

std::vector<Detection> SimulateDetections(const RenderedFrame& frame,
                                          const std::vector<std::string>& categories, double stamp,
                                          const DetectorOptions& options, std::mt19937* rng) {
  std::vector<Detection> out;
  const std::size_t n = static_cast<std::size_t>(std::max(0, frame.width)) *
                        static_cast<std::size_t>(std::max(0, frame.height));
  if (n == 0 || frame.instance.size() != n || frame.category.size() != n) return out;
  const bool has_depth = frame.depth.size() == n;

  // Per-instance statistics (std::map: increasing id order, deterministic).
  std::map<int32_t, InstanceStats> stats;
  for (int32_t v = 0; v < frame.height; ++v) {
    for (int32_t u = 0; u < frame.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * frame.width + u;
      const int32_t id = frame.instance[i];
      if (id <= 0) continue;
      auto [it, fresh] = stats.try_emplace(id);
      InstanceStats& s = it->second;
      if (fresh) {
        s.category = frame.category[i];
        s.x0 = s.x1 = u;
        s.y0 = s.y1 = v;
      }
      ++s.pixels;
      s.x0 = std::min(s.x0, u);
      s.x1 = std::max(s.x1, u);
      s.y0 = std::min(s.y0, v);
      s.y1 = std::max(s.y1, v);
      if (has_depth && frame.depth[i] > 0.0f) s.depths.push_back(frame.depth[i]);
    }
  }

  struct Visible {
    int32_t id;
    const InstanceStats* stats;
    double depth;
  };
  std::vector<Visible> visible;
  for (auto& [id, s] : stats) {
    s.x1 += 1;  // inclusive-exclusive
    s.y1 += 1;
    if (s.pixels < options.min_pixels || s.depths.empty()) continue;
    if (s.category <= 0 || s.category > static_cast<int32_t>(categories.size())) continue;
    const std::size_t mid = s.depths.size() / 2;  // upper median
    std::nth_element(s.depths.begin(), s.depths.begin() + static_cast<std::ptrdiff_t>(mid),
                     s.depths.end());
    const double depth = s.depths[mid];
    if (depth > options.max_depth) continue;
    visible.push_back({id, &s, depth});
  }

  for (const Visible& vis : visible) {
    if (UniformDraw(rng) < options.miss_rate) continue;
    const double conf = Clamp01(DetectionConfidenceMean(options, vis.stats->pixels, vis.depth) +
                                options.conf_noise_sigma * GaussianDraw(rng));
    const std::string label =
        MaybeAlias(categories[static_cast<std::size_t>(vis.stats->category - 1)], options, rng);
    if (conf < options.min_confidence) continue;
    Detection d = MakeBoxAndMask(frame, vis.id, *vis.stats);
    d.label = label;
    d.confidence = conf;
    d.instance_id = vis.id;
    d.category_id = vis.stats->category;
    d.depth = vis.depth;
    d.stamp = stamp;
    out.push_back(std::move(d));
  }

  // False positive: a confusable re-labelling of one visible instance.
  if (UniformDraw(rng) < options.false_positive_rate) {
    struct Candidate {
      const Visible* vis;
      std::vector<std::string> labels;
    };
    std::vector<Candidate> candidates;
    for (const Visible& vis : visible) {
      const std::string& name = categories[static_cast<std::size_t>(vis.stats->category - 1)];
      std::vector<std::string> labels;
      for (const auto& group : options.confusable_groups) {
        if (std::find(group.begin(), group.end(), name) == group.end()) continue;
        for (const std::string& other : group) {
          if (other != name && std::find(labels.begin(), labels.end(), other) == labels.end()) {
            labels.push_back(other);
          }
        }
      }
      if (!labels.empty()) candidates.push_back({&vis, std::move(labels)});
    }
    if (!candidates.empty()) {
      const Candidate& c = candidates[UniformIndex(rng, candidates.size())];
      const std::string& raw = c.labels[UniformIndex(rng, c.labels.size())];
      const double conf =
          Clamp01(options.fp_confidence + options.fp_confidence_sigma * GaussianDraw(rng));
      const std::string label = MaybeAlias(raw, options, rng);
      if (conf >= options.min_confidence) {
        Detection d = MakeBoxAndMask(frame, c.vis->id, *c.vis->stats);
        d.label = label;
        d.confidence = conf;
        d.instance_id = -1;
        d.category_id = c.vis->stats->category;
        d.depth = c.vis->depth;
        d.stamp = stamp;
        out.push_back(std::move(d));
      }
    }
  }
  return out;
}

std::string CanonicalLabel(const std::string& label,
                           const std::map<std::string, std::string>& aliases) {
  for (const auto& [canonical, alias] : aliases) {
    if (alias == label) return canonical;
  }
  return label;
}

}  // namespace intentnav::sim
