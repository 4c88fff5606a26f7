// Simulated open-vocabulary object detector (a stand-in for YOLOE) built on the renderer's
// semantic image. One detection per visible object instance (pixels grouped by instance id,
// not by connected components), with misses, a confidence that grows with the visible pixel
// count and falls with distance, confusable-category false positives and label aliases that
// consumers must map back (CanonicalLabel). Deterministic given the std::mt19937 state: all
// draws are hand-written from raw rng() output.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "intentnav/sim/world/scene_renderer.h"

namespace intentnav::sim {

struct Detection {
  std::string label;        // emitted label (possibly an alias, see CanonicalLabel)
  double confidence = 0.0;  // in [0, 1]
  // Bounding box of the instance's pixels, inclusive-exclusive: x0 <= u < x1, y0 <= v < y1.
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  // Cropped binary mask: (x1 - x0) * (y1 - y0) bytes, row-major inside the box, 1 where the
  // pixel belongs to the object, 0 elsewhere. Image pixel (u, v) is mask[(v - y0) *
  // (x1 - x0) + (u - x0)].
  std::vector<uint8_t> mask;
  int32_t instance_id = -1;  // ground truth, for tests: -1 for a false positive
  int32_t category_id = 0;   // ground truth category of the pixels (also for false positives)
  double depth = 0.0;        // median z-depth of the instance's valid pixels, m
  double stamp = 0.0;

  int32_t width() const { return x1 - x0; }
  int32_t height() const { return y1 - y0; }
  bool InMask(int32_t u, int32_t v) const;  // false outside the box
  int32_t MaskPixels() const;
};

// Canonical category -> alias (the detector's vocabulary).
std::map<std::string, std::string> DefaultLabelAliases();
// Groups of categories a detector confuses with each other.
std::vector<std::vector<std::string>> DefaultConfusableGroups();

struct DetectorOptions {
  int32_t min_pixels = 50;  // instances with fewer visible pixels are never detected
  double max_depth = 5.0;   // m; instances whose median depth is farther are never detected
  double miss_rate = 0.1;   // per instance per frame
  // Emitted only at or above this confidence (the paper's detection threshold); applies to true
  // and false detections alike, so small far objects are missed more often than miss_rate.
  double min_confidence = 0.3;
  // True detections: mean confidence = conf_base + conf_pixel_gain * min(1, pixels /
  // conf_pixel_saturation) - conf_distance_slope * depth, plus conf_noise_sigma * N(0, 1),
  // clamped to [0, 1].
  double conf_base = 0.5;
  double conf_pixel_gain = 0.4;
  double conf_pixel_saturation = 4000.0;  // px
  double conf_distance_slope = 0.05;      // 1/m
  double conf_noise_sigma = 0.05;
  // False positives: at most one per frame, with this probability. It re-labels a visible
  // (detectable) instance whose category is in a confusable group as another member of the
  // group (its box and mask), with confidence fp_confidence + fp_confidence_sigma * N(0, 1).
  double false_positive_rate = 0.05;
  double fp_confidence = 0.38;
  double fp_confidence_sigma = 0.05;
  std::vector<std::vector<std::string>> confusable_groups = DefaultConfusableGroups();
  // Canonical -> alias; the alias is emitted instead with probability alias_rate (true and
  // false detections).
  std::map<std::string, std::string> aliases = DefaultLabelAliases();
  double alias_rate = 0.3;
};

// Mean confidence of a true detection (before noise and clamping).
double DetectionConfidenceMean(const DetectorOptions& options, int32_t pixels, double depth);

// Detections in `frame`. categories[i] is the name of category id i + 1 (e.g.
// HouseObjectCategories()); pixels of unknown category ids are ignored. Instances are visited
// in increasing id order. Per detectable instance the draws are: miss (1), then, if not
// missed, confidence noise (2) and alias (1); then per frame one false-positive draw and, if
// one fires, instance (1), label (1), confidence (2) and alias (1).
std::vector<Detection> SimulateDetections(const RenderedFrame& frame,
                                          const std::vector<std::string>& categories, double stamp,
                                          const DetectorOptions& options, std::mt19937* rng);

// Maps an alias back to its canonical category (identity for any other label).
std::string CanonicalLabel(const std::string& label,
                           const std::map<std::string, std::string>& aliases);

}  // namespace intentnav::sim
