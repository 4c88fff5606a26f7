// Prompt serialisation, exactly the template of paper appendix G: the fixed system text, the
// state block, one candidate block per candidate (ID token, type, BEV pixel position, view
// label, image placeholder) and the output instruction. Returns the text and the ordered
// list of images its placeholders stand for.
//
// Image slots: the <image_bev> in the instruction is the BEV render; the <image_ego> inside
// the k-th <cand> block is candidate k's memory image. The <image_ego> in the instruction's
// description line is part of the fixed text and has no image of its own.
#pragma once

#include <string>
#include <vector>

#include "intentnav/core/status.h"

namespace intentnav::policy {

constexpr int kMaxCandidateIds = 32;  // <id_0> .. <id_31>

enum class CandidateType { kFrontier, kTarget };

struct PromptCandidate {
  CandidateType type = CandidateType::kFrontier;
  int row = 0;  // BEV crop pixel
  int col = 0;
  int image = -1;  // caller's handle of the memory image (returned in PromptImage order)
};

struct PromptInput {
  std::string goal;   // ObjectNav category, e.g. "tv_monitor"
  int agent_row = 0;  // BEV crop pixel of the agent
  int agent_col = 0;
  double agent_yaw_deg = 0.0;               // printed with one decimal
  std::vector<PromptCandidate> candidates;  // frontiers first, the target last
};

enum class ImageKind { kBev, kEgo };
struct PromptImage {
  ImageKind kind = ImageKind::kBev;
  int candidate = -1;  // candidate index (ID) for kEgo
  int image = -1;      // the caller's handle
};

struct Prompt {
  std::string text;
  std::vector<PromptImage> images;  // in placeholder order: BEV first, then one per candidate
};

// kInvalidArgument for an empty goal, more than 32 candidates or a goal with characters
// that would break the template (newline, '*', '<', '>').
Status BuildPrompt(const PromptInput& input, Prompt* out);

// The ID token of candidate k ("<id_k>"); the policy's answer is parsed back by ParseIdToken.
std::string IdToken(int k);
Status ParseIdToken(const std::string& token, int num_candidates, int* k);

}  // namespace intentnav::policy
