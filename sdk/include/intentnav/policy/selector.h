// Candidate selectors behind one interface. A selector returns a probability over the active
// candidates (frontiers first, the verified target last); the decision is drawn from it with
// Decide (argmax for one-hot outputs). Baselines of the paper's comparisons:
//   random   a random frontier until a verified target exists, then the target
//   nearest  the frontier with the smallest geodesic (else Euclidean) distance
//   heading  the frontier needing the smallest turn
// and module selectors loaded on demand (selector_module.h), the learned one among them.
// The three baselines commit to a verified target when one is offered.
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
  // m from the agent's own trajectory (candidates::Candidate::trajectory_distance); NaN unknown.
  double trajectory_distance = std::numeric_limits<double>::quiet_NaN();
  // The frontier the agent is heading for: the one nearest the followed waypoint, within
  // kFollowedRadius (the Navigator marks at most one). Lets a policy keep its intent between
  // decisions, the way a person commits to a direction.
  bool followed = false;
};

// Metres between the followed waypoint and a frontier that still counts as the same intent
// (the training corpus reader uses the same radius).
inline constexpr double kFollowedRadius = 1.5;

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
  // One per candidate: the identity of its memory frame (VisualMemory ids, unique for the
  // navigator's lifetime; 0 when the candidate has none). images[i] is decoded only when the
  // selector's NeedsImage(image_ids[i]) is true, so a selector that caches per-frame work
  // (the learned selector's embeddings) pays one decode per frame, not one per decision.
  std::vector<uint64_t> image_ids;
};

// Seconds of one Select in its stages (Selector::LastTiming).
struct SelectorTiming {
  double encode_s = 0.0;     // building the request
  double transport_s = 0.0;  // network and server
  double parse_s = 0.0;      // reading the answer
};

class Selector {
 public:
  virtual ~Selector() = default;
  virtual const char* name() const = 0;
  // Whether SelectorInput::images should be decoded for this selector (costly: one JPEG
  // decode per candidate per decision).
  virtual bool wants_images() const { return false; }
  // Per frame: whether images[i] must be decoded for the frame `image_id`. Called on the
  // thread that queues the decision (Navigator::Update), while Select may run on the worker:
  // an override that reads a cache must lock it.
  virtual bool NeedsImage(uint64_t image_id) const {
    (void)image_id;
    return wants_images();
  }
  // probabilities: one per candidate, non-negative, summing to 1.
  virtual Status Select(const SelectorInput& input, std::vector<double>* probabilities) = 0;
  // Where the latest successful Select spent its time, for selectors that talk to a server
  // (modules with last_timing); false: nothing to report. Called on the thread of Select.
  virtual bool LastTiming(SelectorTiming* timing) const {
    (void)timing;
    return false;
  }
};

// "random", "nearest" or "heading" (built in; `seed` drives nothing in these deterministic
// baselines), else a selector module of that name (selector_module.h: "learned" is
// libintentnav-learned.so.1, which loads the TorchScript model in `model_dir`, empty:
// DefaultModelDir()). kInvalidArgument for a malformed name, kModuleNotFound /
// kModuleVersion when the module is missing or of another ABI.
Status MakeSelector(const std::string& name, uint32_t seed, const std::string& model_dir,
                    std::unique_ptr<Selector>* out);
// The same, giving a module its configuration section (SelectionOptions::module_options).
Status MakeSelector(const std::string& name, uint32_t seed, const std::string& model_dir,
                    const std::string& module_options, std::unique_ptr<Selector>* out);
// The same with the default model directory.
Status MakeSelector(const std::string& name, uint32_t seed, std::unique_ptr<Selector>* out);

// The model directory used when `selection.model` is empty: $INTENTNAV_MODEL_DIR when set
// and non-empty, else the configured install's <datadir>/intentnav/models/intentnav_selector
// when it exists, else share/intentnav/models/intentnav_selector of the install that holds
// this binary (a relocated install or a package), else the source tree's (which may not
// exist).
std::string DefaultModelDir();

// Index drawn from `probabilities` (validated: finite, >= 0, sum within 1e-6 of 1).
Status Decide(const std::vector<double>& probabilities, std::mt19937* rng, int* index);

// Checks the input every selector relies on: 1..32 candidates, finite values, at most one
// target and only in the last position.
Status ValidateSelectorInput(const SelectorInput& input);

}  // namespace intentnav::policy
