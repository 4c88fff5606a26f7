#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_appearance.h"
#include "intentnav/sim/world/sensor_noise.h"
#include "intentnav/sim/world/simulated_detector.h"

namespace intentnav::sim {
namespace {

// Hand-filled frame: background (structure) at `depth`, no instance.
RenderedFrame MakeFrame(int32_t w, int32_t h, float depth = 3.0f) {
  RenderedFrame f;
  f.width = w;
  f.height = h;
  f.rgb.assign(static_cast<std::size_t>(w) * h * 3, 128);
  f.depth.assign(static_cast<std::size_t>(w) * h, depth);
  f.instance.assign(static_cast<std::size_t>(w) * h, 0);
  f.category.assign(static_cast<std::size_t>(w) * h, 0);
  return f;
}

// Paints [x0, x1) x [y0, y1) with an instance at a constant depth.
void Fill(RenderedFrame* f, int32_t x0, int32_t y0, int32_t x1, int32_t y1, int32_t id,
          const std::string& category, float depth) {
  for (int32_t v = y0; v < y1; ++v) {
    for (int32_t u = x0; u < x1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * f->width + u;
      f->instance[i] = id;
      f->category[i] = CategoryId(category);
      f->depth[i] = depth;
    }
  }
}

DetectorOptions Exact() {
  DetectorOptions o;
  o.miss_rate = 0.0;
  o.false_positive_rate = 0.0;
  o.alias_rate = 0.0;
  o.min_confidence = 0.0;
  return o;
}

const std::vector<std::string>& Cats() { return HouseObjectCategories(); }

TEST(SimulatedDetector, DetectsEveryLargeInstanceOnceWithExactBoxAndMask) {
  RenderedFrame f = MakeFrame(80, 60);
  // Instance 3: an L shape plus a disconnected piece (one detection by instance id).
  Fill(&f, 10, 10, 20, 30, 3, "chair", 2.0f);
  Fill(&f, 20, 25, 30, 30, 3, "chair", 2.0f);
  Fill(&f, 35, 5, 38, 8, 3, "chair", 2.0f);
  Fill(&f, 50, 40, 70, 50, 8, "toilet", 1.5f);  // 200 px rectangle
  Fill(&f, 5, 50, 12, 57, 9, "sink", 1.0f);     // 49 px < min_pixels
  Fill(&f, 72, 0, 80, 20, 11, "bed", 5.5f);     // 160 px beyond max_depth
  std::mt19937 rng(1);
  const auto dets = SimulateDetections(f, Cats(), 12.5, Exact(), &rng);
  ASSERT_EQ(dets.size(), 2u);
  const Detection& a = dets[0];
  EXPECT_EQ(a.instance_id, 3);
  EXPECT_EQ(a.label, "chair");
  EXPECT_EQ(a.category_id, CategoryId("chair"));
  EXPECT_EQ(a.x0, 10);
  EXPECT_EQ(a.y0, 5);
  EXPECT_EQ(a.x1, 38);
  EXPECT_EQ(a.y1, 30);
  EXPECT_EQ(a.mask.size(), static_cast<std::size_t>(28 * 25));
  EXPECT_EQ(a.MaskPixels(), 200 + 50 + 9);
  EXPECT_TRUE(a.InMask(36, 6));
  EXPECT_FALSE(a.InMask(25, 10));
  EXPECT_FALSE(a.InMask(0, 0));
  EXPECT_DOUBLE_EQ(a.depth, 2.0);
  EXPECT_DOUBLE_EQ(a.stamp, 12.5);
  const Detection& b = dets[1];
  EXPECT_EQ(b.instance_id, 8);
  EXPECT_EQ(b.label, "toilet");
  EXPECT_EQ(b.x0, 50);
  EXPECT_EQ(b.y0, 40);
  EXPECT_EQ(b.x1, 70);
  EXPECT_EQ(b.y1, 50);
  EXPECT_EQ(b.MaskPixels(), 200);
  for (const Detection& d : dets) {
    EXPECT_GE(d.confidence, 0.0);
    EXPECT_LE(d.confidence, 1.0);
  }
  // Exactly min_pixels is enough.
  Fill(&f, 5, 50, 12, 57, 0, "", 3.0f);
  Fill(&f, 5, 50, 15, 55, 9, "sink", 1.0f);  // 50 px
  const auto dets2 = SimulateDetections(f, Cats(), 0.0, Exact(), &rng);
  ASSERT_EQ(dets2.size(), 3u);
  EXPECT_EQ(dets2[2].instance_id, 9);
}

TEST(SimulatedDetector, MissRateOneDetectsNothing) {
  RenderedFrame f = MakeFrame(64, 48);
  Fill(&f, 10, 10, 40, 40, 1, "sofa", 1.0f);
  DetectorOptions o = Exact();
  o.miss_rate = 1.0;
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(SimulateDetections(f, Cats(), 0, o, &rng).empty());
}

TEST(SimulatedDetector, MissFrequencyMatchesRate) {
  RenderedFrame f = MakeFrame(64, 48);
  Fill(&f, 10, 10, 40, 40, 1, "table", 1.0f);
  DetectorOptions o = Exact();
  o.miss_rate = 0.1;
  std::mt19937 rng(3);
  const int n = 2000;
  int misses = 0;
  for (int i = 0; i < n; ++i) misses += SimulateDetections(f, Cats(), 0, o, &rng).empty();
  const double sigma = std::sqrt(n * 0.1 * 0.9);
  EXPECT_NEAR(misses, n * 0.1, 3 * sigma);
}

TEST(SimulatedDetector, FalsePositivesComeFromTheConfusableGroup) {
  RenderedFrame f = MakeFrame(64, 48);
  Fill(&f, 5, 5, 20, 30, 4, "chair", 2.0f);
  Fill(&f, 30, 5, 60, 30, 6, "toilet", 2.0f);  // in no group
  DetectorOptions o = Exact();
  o.false_positive_rate = 1.0;
  std::mt19937 rng(4);
  const std::set<std::string> group{"stool", "seating", "bench"};
  std::set<std::string> seen;
  for (int i = 0; i < 300; ++i) {
    const auto dets = SimulateDetections(f, Cats(), 0, o, &rng);
    int fps = 0;
    for (const Detection& d : dets) {
      if (d.instance_id != -1) continue;
      ++fps;
      EXPECT_TRUE(group.count(d.label)) << d.label;
      seen.insert(d.label);
      EXPECT_EQ(d.category_id, CategoryId("chair"));
      EXPECT_EQ(d.x0, 5);
      EXPECT_EQ(d.x1, 20);
      EXPECT_EQ(d.MaskPixels(), 15 * 25);
      EXPECT_LT(d.confidence, 0.7);
    }
    EXPECT_EQ(fps, 1);
    EXPECT_EQ(dets.size(), 3u);
  }
  EXPECT_EQ(seen, group);
  // Only a toilet visible: nothing to confuse.
  RenderedFrame g = MakeFrame(64, 48);
  Fill(&g, 30, 5, 60, 30, 6, "toilet", 2.0f);
  for (int i = 0; i < 50; ++i) {
    for (const Detection& d : SimulateDetections(g, Cats(), 0, o, &rng)) {
      EXPECT_NE(d.instance_id, -1);
    }
  }
  // Default rate: false positives are rare.
  o.false_positive_rate = 0.05;
  int fps = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    for (const Detection& d : SimulateDetections(f, Cats(), 0, o, &rng)) fps += d.instance_id < 0;
  }
  EXPECT_NEAR(fps, n * 0.05, 3 * std::sqrt(n * 0.05 * 0.95));
}

TEST(SimulatedDetector, AliasesAtTheConfiguredRateAndCanonicalLabelInverts) {
  RenderedFrame f = MakeFrame(64, 48);
  Fill(&f, 5, 5, 30, 40, 1, "sofa", 2.0f);
  Fill(&f, 35, 5, 60, 40, 2, "plant", 2.0f);
  DetectorOptions o = Exact();
  o.alias_rate = 0.3;
  std::mt19937 rng(5);
  const int n = 2000;
  int couch = 0, potted = 0;
  for (int i = 0; i < n; ++i) {
    const auto dets = SimulateDetections(f, Cats(), 0, o, &rng);
    ASSERT_EQ(dets.size(), 2u);
    EXPECT_TRUE(dets[0].label == "sofa" || dets[0].label == "couch");
    EXPECT_TRUE(dets[1].label == "plant" || dets[1].label == "potted_plant");
    couch += dets[0].label == "couch";
    potted += dets[1].label == "potted_plant";
    EXPECT_EQ(CanonicalLabel(dets[0].label, o.aliases), "sofa");
    EXPECT_EQ(CanonicalLabel(dets[1].label, o.aliases), "plant");
  }
  const double sigma = std::sqrt(n * 0.3 * 0.7);
  EXPECT_NEAR(couch, n * 0.3, 3 * sigma);
  EXPECT_NEAR(potted, n * 0.3, 3 * sigma);
  EXPECT_EQ(CanonicalLabel("tv", o.aliases), "tv_monitor");
  EXPECT_EQ(CanonicalLabel("chair", o.aliases), "chair");
  EXPECT_EQ(CanonicalLabel("couch", {}), "couch");
}

TEST(SimulatedDetector, ConfidenceFallsWithDistanceAndGrowsWithSize) {
  DetectorOptions o = Exact();
  double last = 2.0;
  for (float z : {1.0f, 2.0f, 3.0f, 4.0f}) {
    RenderedFrame f = MakeFrame(64, 48);
    Fill(&f, 10, 10, 40, 40, 1, "bed", z);
    // Noise-free: exactly the model, strictly decreasing.
    o.conf_noise_sigma = 0.0;
    std::mt19937 rng(6);
    const auto dets = SimulateDetections(f, Cats(), 0, o, &rng);
    ASSERT_EQ(dets.size(), 1u);
    EXPECT_NEAR(dets[0].confidence, DetectionConfidenceMean(o, 900, z), 1e-12);
    EXPECT_LT(dets[0].confidence, last);
    last = dets[0].confidence;
    // With the default noise, the mean over many frames decreases as well.
    o.conf_noise_sigma = 0.05;
    double sum = 0;
    for (int i = 0; i < 400; ++i) sum += SimulateDetections(f, Cats(), 0, o, &rng)[0].confidence;
    EXPECT_NEAR(sum / 400, DetectionConfidenceMean(o, 900, z), 0.01);
  }
  EXPECT_GT(DetectionConfidenceMean(o, 4000, 2.0), DetectionConfidenceMean(o, 100, 2.0));
}

TEST(SimulatedDetector, DeterministicForAFixedSeed) {
  RenderedFrame f = MakeFrame(64, 48);
  Fill(&f, 5, 5, 20, 30, 1, "chair", 2.0f);
  Fill(&f, 25, 5, 60, 30, 2, "sofa", 3.0f);
  Fill(&f, 5, 35, 60, 45, 3, "table", 4.0f);
  DetectorOptions o;
  o.false_positive_rate = 0.5;
  std::mt19937 a(77), b(77);
  for (int i = 0; i < 100; ++i) {
    const auto da = SimulateDetections(f, Cats(), i, o, &a);
    const auto db = SimulateDetections(f, Cats(), i, o, &b);
    ASSERT_EQ(da.size(), db.size());
    for (std::size_t k = 0; k < da.size(); ++k) {
      EXPECT_EQ(da[k].label, db[k].label);
      EXPECT_EQ(da[k].confidence, db[k].confidence);
      EXPECT_EQ(da[k].instance_id, db[k].instance_id);
      EXPECT_EQ(da[k].mask, db[k].mask);
    }
  }
  // The default min_confidence applies.
  std::mt19937 c(8);
  for (int i = 0; i < 100; ++i) {
    for (const Detection& d : SimulateDetections(f, Cats(), 0, o, &c)) {
      EXPECT_GE(d.confidence, o.min_confidence);
    }
  }
}

TEST(SensorNoise, OffByDefault) {
  RenderedFrame f = MakeFrame(32, 24);
  Fill(&f, 5, 5, 8, 20, 1, "chair", 1.0f);
  const RenderedFrame clean = f;
  std::mt19937 rng(9);
  const std::mt19937 before = rng;
  ApplyDepthNoise(DepthNoiseOptions{}, &rng, &f);
  EXPECT_EQ(f.depth, clean.depth);
  const PlanarPose p{1.0, 2.0, 0.5};
  const PlanarPose q = AddPoseNoise(p, PoseNoiseOptions{}, &rng);
  EXPECT_EQ(q.x, 1.0);
  EXPECT_EQ(q.yaw, 0.5);
  EXPECT_TRUE(rng == before);
}

TEST(SensorNoise, DepthSigmaFollowsTheModel) {
  DepthNoiseOptions o;
  o.enabled = true;
  for (float z : {1.0f, 4.0f}) {
    RenderedFrame f = MakeFrame(300, 300, z);  // flat: no edges, no instances
    std::mt19937 rng(10);
    ApplyDepthNoise(o, &rng, &f);
    double sum = 0, sum2 = 0;
    for (float d : f.depth) {
      ASSERT_GT(d, 0.0f);
      sum += d - z;
      sum2 += (d - z) * (d - z);
    }
    const double n = static_cast<double>(f.depth.size());
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    const double model = DepthNoiseSigma(o, z);
    EXPECT_NEAR(model, 0.001 + 0.0019 * z * z, 1e-12);
    EXPECT_NEAR(sd, model, 0.1 * model) << z;
    EXPECT_NEAR(mean, 0.0, 5 * model / std::sqrt(n)) << z;
  }
}

TEST(SensorNoise, EdgeDropoutOnlyAtDepthEdges) {
  RenderedFrame f = MakeFrame(64, 48, 3.0f);
  Fill(&f, 10, 10, 40, 30, 1, "cabinet", 1.0f);
  Fill(&f, 40, 10, 50, 30, 2, "cabinet", 1.05f);  // a 0.05 m step: not an edge
  const RenderedFrame clean = f;
  auto is_edge = [&](int u, int v) {
    const float z = clean.depth[v * 64 + u];
    const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
      const int uu = u + du[k], vv = v + dv[k];
      if (uu < 0 || uu >= 64 || vv < 0 || vv >= 48) continue;
      if (std::abs(clean.depth[vv * 64 + uu] - z) > 0.1f) return true;
    }
    return false;
  };
  DepthNoiseOptions o;
  o.enabled = true;
  o.sigma_a = o.sigma_b = 0.0;
  o.thin_dropout = 0.0;
  o.edge_dropout = 1.0;
  std::mt19937 rng(11);
  ApplyDepthNoise(o, &rng, &f);
  int edges = 0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const bool edge = is_edge(u, v);
      edges += edge;
      EXPECT_EQ(f.depth[v * 64 + u], edge ? 0.0f : clean.depth[v * 64 + u]) << u << "," << v;
    }
  }
  // Both sides of the 1 m / 3 m outlines; the 0.05 m step between the objects is no edge.
  EXPECT_GT(edges, 100);
  // With probability 0.5: only edge pixels drop, about half of them.
  o.edge_dropout = 0.5;
  int dropped = 0;
  for (int trial = 0; trial < 20; ++trial) {
    f = clean;
    ApplyDepthNoise(o, &rng, &f);
    for (int v = 0; v < 48; ++v) {
      for (int u = 0; u < 64; ++u) {
        if (f.depth[v * 64 + u] == 0.0f) {
          EXPECT_TRUE(is_edge(u, v));
          ++dropped;
        }
      }
    }
  }
  const double n = 20.0 * edges;
  EXPECT_NEAR(dropped, 0.5 * n, 3 * std::sqrt(n * 0.25));
}

TEST(SensorNoise, ThinStructuresLoseDepth) {
  RenderedFrame f = MakeFrame(64, 48, 2.0f);
  Fill(&f, 10, 5, 13, 40, 1, "chair", 2.0f);  // 3 px wide (a leg), same depth: no edge
  Fill(&f, 30, 5, 50, 40, 2, "table", 2.0f);  // 20 px wide
  const RenderedFrame clean = f;
  DepthNoiseOptions o;
  o.enabled = true;
  o.sigma_a = o.sigma_b = 0.0;
  o.edge_dropout = 0.0;
  o.thin_dropout = 1.0;
  std::mt19937 rng(12);
  ApplyDepthNoise(o, &rng, &f);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const bool thin = clean.instance[v * 64 + u] == 1;
      EXPECT_EQ(f.depth[v * 64 + u], thin ? 0.0f : 2.0f);
    }
  }
}

TEST(SensorNoise, DeterministicForAFixedSeed) {
  RenderedFrame f = MakeFrame(64, 48, 3.0f);
  Fill(&f, 10, 10, 14, 30, 1, "chair", 1.0f);
  DepthNoiseOptions o;
  o.enabled = true;
  RenderedFrame a = f, b = f;
  std::mt19937 ra(13), rb(13);
  ApplyDepthNoise(o, &ra, &a);
  ApplyDepthNoise(o, &rb, &b);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.depth, f.depth);
}

TEST(SensorNoise, PoseNoiseStatistics) {
  PoseNoiseOptions o;
  o.enabled = true;
  std::mt19937 rng(14);
  const int n = 20000;
  double sx = 0, sx2 = 0, sy = 0, sy2 = 0, st = 0, st2 = 0;
  for (int i = 0; i < n; ++i) {
    const PlanarPose p = AddPoseNoise(PlanarPose{1.0, -2.0, 0.3}, o, &rng);
    sx += p.x - 1.0;
    sx2 += (p.x - 1.0) * (p.x - 1.0);
    sy += p.y + 2.0;
    sy2 += (p.y + 2.0) * (p.y + 2.0);
    st += p.yaw - 0.3;
    st2 += (p.yaw - 0.3) * (p.yaw - 0.3);
  }
  EXPECT_NEAR(sx / n, 0.0, 5 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(sy / n, 0.0, 5 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(st / n, 0.0, 5 * 0.005 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sx2 / n), 0.01, 0.0005);
  EXPECT_NEAR(std::sqrt(sy2 / n), 0.01, 0.0005);
  EXPECT_NEAR(std::sqrt(st2 / n), 0.005, 0.00025);
  // 3-D pose: x, y and yaw perturbed, height, roll and pitch kept.
  Pose3 body = Pose3::Identity();
  body.translation() = Eigen::Vector3d(1.0, 2.0, 0.4);
  body.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Pose3 noisy = AddPoseNoise(body, o, &rng);
  EXPECT_DOUBLE_EQ(noisy.translation().z(), 0.4);
  EXPECT_NEAR(noisy.translation().x(), 1.0, 0.06);
  EXPECT_NE(noisy.translation().x(), 1.0);
  EXPECT_NEAR(noisy.linear()(2, 2), 1.0, 1e-12);
  const double yaw = std::atan2(noisy.linear()(1, 0), noisy.linear()(0, 0));
  EXPECT_NEAR(yaw, 0.7, 0.03);
}

}  // namespace
}  // namespace intentnav::sim
