// Candidate selectors behind one interface. A selector returns a probability over the active
// candidates (frontiers first, the verified target last); the decision is drawn from it with
// Decide (argmax for one-hot outputs). Baselines of the paper's comparisons:
//   random   a random frontier until a verified target exists, then the target
//   nearest  the frontier with the smallest geodesic (else Euclidean) distance
//   heading  the frontier needing the smallest turn
// All three commit to a verified target when one is offered.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "intentnav/candidates/geometry_feature.h"
#include "intentnav/core/status.h"
#include "intentnav/policy/prompt.h"

namespace intentnav::policy {

struct SelectorCandidate {
  CandidateType type = CandidateType::kFrontier;
  Eigen::Vector2d world = Eigen::Vector2d::Zero();             // m
  candidates::GeometryFeature feature{0.0, 0.0, 1.0};          // eq. 4
  double geodesic = std::numeric_limits<double>::quiet_NaN();  // m from the agent; NaN unknown
};

struct SelectorInput {
  std::string goal;
  Eigen::Vector2d agent = Eigen::Vector2d::Zero();  // m
  double agent_yaw = 0.0;                           // rad
  std::vector<SelectorCandidate> candidates;        // at most 32
  // What a VLM sees (filled by the Navigator): the BEV render (RGB 448 x 448), the appendix G
  // prompt, and one memory image per candidate when the selector wants_images().
  cv::Mat bev;
  std::string prompt;
  std::vector<cv::Mat> images;
};

class Selector {
 public:
  virtual ~Selector() = default;
  virtual const char* name() const = 0;
  // Whether SelectorInput::images should be decoded for this selector (costly: one JPEG
  // decode per candidate per decision).
  virtual bool wants_images() const { return false; }
  // probabilities: one per candidate, non-negative, summing to 1.
  virtual Status Select(const SelectorInput& input, std::vector<double>* probabilities) = 0;
};

// "random", "nearest" or "heading"; kInvalidArgument otherwise. `seed` drives nothing in the
// deterministic baselines.
Status MakeSelector(const std::string& name, uint32_t seed, std::unique_ptr<Selector>* out);

// Index drawn from `probabilities` (validated: finite, >= 0, sum within 1e-6 of 1).
Status Decide(const std::vector<double>& probabilities, std::mt19937* rng, int* index);

// Checks the input every selector relies on: 1..32 candidates, finite values, at most one
// target and only in the last position.
Status ValidateSelectorInput(const SelectorInput& input);

}  // namespace intentnav::policy
