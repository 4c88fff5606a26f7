#include "intentnav/sim/world/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace intentnav::sim {

double UniformDraw(std::mt19937* rng) {
  // (k + 0.5) / 2^32 for k in [0, 2^32): strictly inside (0, 1).
  return (static_cast<double>((*rng)()) + 0.5) * (1.0 / 4294967296.0);
}

double GaussianDraw(std::mt19937* rng) {
  const double u1 = UniformDraw(rng);
  const double u2 = UniformDraw(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double DepthNoiseSigma(const DepthNoiseOptions& options, double z) {
  return options.sigma_a + options.sigma_b * z * z;
}

void ApplyDepthNoise(const DepthNoiseOptions& options, std::mt19937* rng, RenderedFrame* frame) {
  if (!options.enabled) return;
  const int32_t w = frame->width, h = frame->height;
  std::vector<float>& depth = frame->depth;
  if (w <= 0 || h <= 0 || depth.size() != static_cast<std::size_t>(w) * h) return;
  const bool has_instance = frame->instance.size() == depth.size();

  // Dropout probability per pixel, decided on the clean depth. A pixel that is both at an
  // edge and thin gets one draw, with the larger probability.
  std::vector<float> drop_p(depth.size(), 0.0f);
  if (options.edge_dropout > 0.0) {
    const float jump = static_cast<float>(options.edge_jump);
    for (int32_t v = 0; v < h; ++v) {
      for (int32_t u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const float z = depth[i];
        if (!(z > 0.0f)) continue;
        bool edge = false;
        auto check = [&](std::size_t j) {
          const float zn = depth[j];
          if (zn > 0.0f && std::abs(zn - z) > jump) edge = true;
        };
        if (u > 0) check(i - 1);
        if (u + 1 < w) check(i + 1);
        if (v > 0) check(i - w);
        if (v + 1 < h) check(i + w);
        if (edge) drop_p[i] = static_cast<float>(options.edge_dropout);
      }
    }
  }
  if (options.thin_dropout > 0.0 && options.thin_width_px > 1 && has_instance) {
    for (int32_t v = 0; v < h; ++v) {
      const int32_t* row = frame->instance.data() + static_cast<std::size_t>(v) * w;
      int32_t u = 0;
      while (u < w) {
        int32_t end = u + 1;
        while (end < w && row[end] == row[u]) ++end;
        if (row[u] > 0 && end - u < options.thin_width_px) {
          for (int32_t k = u; k < end; ++k) {
            float& p = drop_p[static_cast<std::size_t>(v) * w + k];
            p = std::max(p, static_cast<float>(options.thin_dropout));
          }
        }
        u = end;
      }
    }
  }

  const bool noise = options.sigma_a > 0.0 || options.sigma_b > 0.0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    float& z = depth[i];
    if (!(z > 0.0f)) continue;
    if (drop_p[i] > 0.0f && UniformDraw(rng) < drop_p[i]) {
      z = 0.0f;
      continue;
    }
    if (noise) {
      const double noisy = z + DepthNoiseSigma(options, z) * GaussianDraw(rng);
      z = noisy > 0.0 ? static_cast<float>(noisy) : 0.0f;
    }
  }
}

PlanarPose AddPoseNoise(const PlanarPose& pose, const PoseNoiseOptions& options,
                        std::mt19937* rng) {
  if (!options.enabled) return pose;
  PlanarPose out = pose;
  out.x += options.sigma_xy * GaussianDraw(rng);
  out.y += options.sigma_xy * GaussianDraw(rng);
  out.yaw += options.sigma_yaw * GaussianDraw(rng);
  return out;
}

Pose3 AddPoseNoise(const Pose3& pose, const PoseNoiseOptions& options, std::mt19937* rng) {
  if (!options.enabled) return pose;
  const PlanarPose d = AddPoseNoise(PlanarPose{}, options, rng);
  Pose3 out = pose;
  out.translation().x() += d.x;
  out.translation().y() += d.y;
  out.linear() =
      Eigen::AngleAxisd(d.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * pose.linear();
  return out;
}

}  // namespace intentnav::sim
