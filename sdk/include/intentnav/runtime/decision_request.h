// One decision as the selector sees it: the candidate set (frontiers and the target, with
// geodesic distances), the BEV render, the prompt and the candidates' memory images, built
// from the navigator's state; and the record kept of it (Navigator::LastDecision).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/candidates/visual_memory.h"
#include "intentnav/core/status.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/policy/prompt.h"
#include "intentnav/policy/selector.h"
#include "intentnav/runtime/decision_scheduler.h"
#include "intentnav/runtime/latency_stats.h"
#include "intentnav/runtime/navigator_options.h"

namespace intentnav::runtime {

// One decision, as the selector saw it and as it was resolved.
struct DecisionRecord {
  uint64_t id = 0;
  double stamp = 0.0;
  Trigger trigger = Trigger::kNone;
  std::vector<candidates::Candidate> candidates;
  std::vector<double> probabilities;
  int32_t chosen = -1;
  // The candidate nearest the waypoint followed when the decision was requested
  // (policy::SelectorCandidate::followed); -1 when none.
  int32_t followed = -1;
  cv::Mat bev;  // RGB 448 x 448 render the selector saw
  policy::Prompt prompt;
  // Who resolved it: the selector asked (its name()) or, when that one failed, timed out or
  // answered garbage, the fallback baseline (fallback = true, `failure` says why). Empty
  // while unresolved; a failure without fallback leaves chosen = -1 and fills `failure`.
  std::string selector;
  bool fallback = false;
  std::string failure;
};

// The navigator state a decision is built from.
struct DecisionContext {
  const NavigatorOptions* options = nullptr;
  const std::string* goal = nullptr;
  const map::BevMap* map = nullptr;
  const std::deque<Eigen::Vector2d>* trajectory = nullptr;
  candidates::VisualMemory* memory = nullptr;
  const policy::Selector* selector = nullptr;  // asked which memory images it needs
  std::optional<Waypoint> followed;            // the waypoint followed now, if any
};

// The selector's input for `cands` and the record of decision `id` requested at `now`.
Status BuildSelectorInput(const DecisionContext& context, std::vector<candidates::Candidate> cands,
                          uint64_t id, double now, Trigger trigger, policy::SelectorInput* input,
                          DecisionRecord* record, LatencyStats* latency);

// The local crop of the map with the agent, its trajectory and `cands` (RGB 448 x 448).
Status RenderSearchBev(const NavigatorOptions& options, const map::BevMap& map,
                       const std::deque<Eigen::Vector2d>& trajectory,
                       const std::vector<candidates::Candidate>& cands, bool draw_ids,
                       cv::Mat* out);

// The decoded memory image of a candidate (RGB).
Status CandidateImageOf(candidates::VisualMemory* memory, const candidates::Candidate& c,
                        cv::Mat* out);

}  // namespace intentnav::runtime
