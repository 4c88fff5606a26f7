// The learned selector: an exported TorchScript model (the training package's
// `intentnav-selector/1` format) scores the candidates from the BEV render, the goal, the
// agent's heading, each candidate's geometry (eq. 4, and for four-feature models the path
// length, PathFeature in learned_inputs.h) and the embedding of its memory frame.
//
// A model directory holds three files:
//   ego_encoder.pt    forward(images: uint8 [M, S, S, 3]) -> float32 [M, E]
//   selector_head.pt  forward(bev: uint8 [1, B, B, 3], goal: int64 [1], state: float32 [1, 2],
//                             ego: float32 [1, N, E], has_image: float32 [1, N],
//                             geometry: float32 [1, N, G], ctype: int64 [1, N])
//                     -> logits float32 [1, N]
//   model.json        {"format": "intentnav-selector/1", "bev_size": B, "ego_size": S,
//                      "embed_dim": E, "max_candidates": <= 32, "categories": [...],
//                      "candidate_types": 2 | 3 (optional, 2), "geometry_features": 3 | 4
//                      | 5 (optional, 3), ...}
// state = [sin(agent_yaw), cos(agent_yaw)]; geometry = (d_norm, sin, cos) of eq. 4, then
// PathFeature when G >= 4, VisitFeature when G = 5; ctype 0 frontier, 1 target, 2 the followed
// frontier (3 types only); has_image 1 where the candidate has a memory frame (its ego row is then
// the frame's embedding, else zeros). The images are preprocessed with PrepareBevInput /
// PrepareEgoInput (learned_inputs.h), as the labeling tool does.
//
// Embeddings are cached per memory frame (SelectorInput::image_ids, LRU-bounded), so in steady
// state a frame is decoded and encoded once, when it is born; all cache misses of a decision
// are encoded in one batched ego_encoder call. Probabilities are the softmax (in double) of the
// N logits.
//
// Only built with INTENTNAV_WITH_TORCH (INTENTNAV_HAVE_TORCH defined). No torch type appears
// here; every torch exception is converted to a Status.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/policy/selector.h"

namespace intentnav::policy {

struct LearnedSelectorOptions {
  // Intra-op threads of libtorch, set once at Load with torch::set_num_threads. The setting
  // is process-global (it applies to every libtorch user of the process); 0 leaves it alone.
  int threads = 1;
  // Frame embeddings kept (least recently used dropped). 0 disables the cache: every
  // decision decodes and encodes every candidate's frame.
  std::size_t cache_entries = 1024;
  // The paper's inference (appendix F): the model argmax-decodes one <id_k> token, so Select
  // returns a one-hot at the most probable candidate (ties: the lowest index). true returns
  // the softmax itself and the Navigator draws from it (exploration, diagnostics).
  bool sample = false;
};

// Monotonic since Load (or ResetCounters); only successful Select calls count.
struct LearnedSelectorCounters {
  uint64_t selects = 0;         // successful Select calls
  uint64_t cache_hits = 0;      // candidate frames whose embedding came from the cache
  uint64_t cache_misses = 0;    // candidate frames (id != 0) not in the cache
  uint64_t encodes = 0;         // images run through ego_encoder
  uint64_t encoder_calls = 0;   // ego_encoder forward calls (at most one per Select)
  uint64_t missing_images = 0;  // uncached frames without an image: scored as has_image = 0
};

class LearnedSelector final : public Selector {
 public:
  // Loads and checks the model (each file, model.json's fields, one dry run of both modules).
  // kIo: a missing file or unloadable/unrunnable TorchScript (the message names the path);
  // kConfigInvalidValue: a malformed model.json or modules disagreeing with it;
  // kInvalidArgument: bad options.
  static Status Load(const std::string& model_dir, const LearnedSelectorOptions& options,
                     std::unique_ptr<LearnedSelector>* out);
  ~LearnedSelector() override;
  LearnedSelector(const LearnedSelector&) = delete;
  LearnedSelector& operator=(const LearnedSelector&) = delete;

  const char* name() const override { return "learned"; }
  bool wants_images() const override { return true; }
  // True iff image_id != 0 and its embedding is not cached. Thread-safe.
  bool NeedsImage(uint64_t image_id) const override;
  // Needs input.bev (RGB CV_8UC3). images / image_ids: empty or one per candidate. A
  // candidate with id 0 and a non-empty image is encoded without caching. Errors leave the
  // cache and counters unchanged: kUnknownCategory (goal not in model.json's categories),
  // kInvalidArgument / kNonFinite / kUnsupportedEncoding (input), kSelectorFailed (inference
  // failed, or non-finite outputs). probabilities: one-hot at the argmax, or the softmax
  // with options.sample.
  Status Select(const SelectorInput& input, std::vector<double>* probabilities) override;

  LearnedSelectorCounters counters() const;
  void ResetCounters();
  std::size_t cache_size() const;
  void ClearCache();
  const std::vector<std::string>& categories() const;
  int embed_dim() const;
  int bev_size() const;
  int ego_size() const;
  int max_candidates() const;
  const std::string& model_dir() const;

 private:
  struct Impl;
  explicit LearnedSelector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentnav::policy
