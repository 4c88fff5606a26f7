// Optional sensor realism for simulated frames: distance-dependent depth noise, missing depth
// at depth edges and thin structures, and planar pose noise. Everything is off by default and
// deterministic given the std::mt19937 state: the uniform and Gaussian draws are hand-written
// from raw rng() output (the std distributions are not specified bit-exactly).
#pragma once

#include <cstdint>
#include <random>

#include "intentnav/core/pose.h"
#include "intentnav/sim/world/scene_renderer.h"

namespace intentnav::sim {

// Uniform in the open interval (0, 1), from one rng() call.
double UniformDraw(std::mt19937* rng);
// Standard normal (Box-Muller, cosine branch), from two rng() calls.
double GaussianDraw(std::mt19937* rng);

struct DepthNoiseOptions {
  bool enabled = false;  // master switch: false leaves the frame untouched
  // Gaussian depth noise with sigma(z) = sigma_a + sigma_b * z^2 (Kinect-style axial model).
  double sigma_a = 0.001;   // m
  double sigma_b = 0.0019;  // 1/m
  // Depth edges: a pixel whose depth differs by more than edge_jump from a valid 4-neighbour
  // is dropped (set to 0) with probability edge_dropout. Both sides of an edge qualify.
  double edge_jump = 0.1;  // m
  double edge_dropout = 0.5;
  // Thin structures: pixels in a row run of one object instance (id > 0) shorter than
  // thin_width_px are dropped with probability thin_dropout.
  int32_t thin_width_px = 6;
  double thin_dropout = 0.5;
};

// Depth sigma of the model at z-depth z.
double DepthNoiseSigma(const DepthNoiseOptions& options, double z);

// Applies dropout (decided on the clean depth) and then noise to the valid (> 0) depth pixels
// of `frame`, in place. Missing depth is 0; a noisy value <= 0 also becomes 0. RGB and the
// semantic images are not changed. Does nothing (and draws nothing) when !options.enabled.
void ApplyDepthNoise(const DepthNoiseOptions& options, std::mt19937* rng, RenderedFrame* frame);

struct PoseNoiseOptions {
  bool enabled = false;
  double sigma_xy = 0.01;    // m, per axis
  double sigma_yaw = 0.005;  // rad
};

struct PlanarPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// Adds independent Gaussian noise to x, y and yaw (three draws, in that order). Returns the
// pose unchanged (no draws) when !options.enabled.
PlanarPose AddPoseNoise(const PlanarPose& pose, const PoseNoiseOptions& options, std::mt19937* rng);
// Same on a 3-D pose: perturbs the world x, y of the translation and rotates about the world
// z axis by the yaw noise; height, roll and pitch are kept.
Pose3 AddPoseNoise(const Pose3& pose, const PoseNoiseOptions& options, std::mt19937* rng);

}  // namespace intentnav::sim
