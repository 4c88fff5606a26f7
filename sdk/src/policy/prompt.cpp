#include "intentnav/policy/prompt.h"

#include <cmath>
#include <cstdio>

namespace intentnav::policy {
namespace {

constexpr const char* kInstruction =
    "Imagine you are an autonomous robot in an indoor habitat environment.\n"
    "Inputs:\n"
    "- BEV grid map <image_bev> showing free space (white), occupied space (black), unexplored "
    "area (gray), frontier candidates (green dots), robot pose/heading (red arrow), past "
    "trajectory (blue line), and egocentric camera field of view (yellow cone). An orange dot "
    "may appear on the BEV map indicating the detected goal location.\n"
    "- Each candidate is paired with an egocentric RGB memory image <image_ego>, which provides "
    "local visual context around that candidate.\n"
    "- Goal: search for and navigate to **";
constexpr const char* kOutputInstruction =
    "Choose one candidate token. Output only one token in the form <id_k>.";

}  // namespace

std::string IdToken(int k) { return "<id_" + std::to_string(k) + ">"; }

Status ParseIdToken(const std::string& token, int num_candidates, int* k) {
  if (k == nullptr) return Status(StatusCode::kNullArgument, "output is NULL");
  int value = -1;
  char tail = 0;
  if (std::sscanf(token.c_str(), "<id_%d>%c", &value, &tail) != 1 || token != IdToken(value)) {
    return Status(StatusCode::kInvalidArgument, "'" + token + "' is not a candidate ID token");
  }
  if (value < 0 || value >= num_candidates) {
    return Status(StatusCode::kIndexOutOfRange, token + " is not an active candidate (" +
                                                    std::to_string(num_candidates) + " active)");
  }
  *k = value;
  return Status::Ok();
}

Status BuildPrompt(const PromptInput& in, Prompt* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "prompt output is NULL");
  if (in.goal.empty()) return Status(StatusCode::kInvalidArgument, "goal is empty");
  if (in.goal.find_first_of("\n\r*<>") != std::string::npos) {
    return Status(StatusCode::kInvalidArgument,
                  "goal '" + in.goal + "' contains template characters");
  }
  if (in.candidates.size() > static_cast<std::size_t>(kMaxCandidateIds)) {
    return Status(StatusCode::kInvalidArgument,
                  std::to_string(in.candidates.size()) + " candidates exceed the 32 ID tokens");
  }
  if (!std::isfinite(in.agent_yaw_deg))
    return Status(StatusCode::kNonFinite, "agent yaw is not finite");
  Prompt p;
  p.text = kInstruction;
  p.text += in.goal;
  p.text += "**.\n\n";
  char line[160];
  std::snprintf(line, sizeof line, "<state> <s> pos=(%d, %d) yaw_deg=%.1f <e_s>\n\n", in.agent_row,
                in.agent_col, in.agent_yaw_deg);
  p.text += line;
  p.images.push_back({ImageKind::kBev, -1, -1});
  p.text += "<candidates>\n";
  for (std::size_t k = 0; k < in.candidates.size(); ++k) {
    const PromptCandidate& c = in.candidates[k];
    const bool target = c.type == CandidateType::kTarget;
    std::snprintf(line, sizeof line,
                  "<cand> id_token=%s type=%s pos=(%d, %d) %s <image_ego> <e_cand>\n",
                  IdToken(static_cast<int>(k)).c_str(), target ? "target" : "frontier", c.row,
                  c.col, target ? "Target view" : "Frontier view");
    p.text += line;
    p.images.push_back({ImageKind::kEgo, static_cast<int>(k), c.image});
  }
  p.text += "</candidates>\n\n";
  p.text += kOutputInstruction;
  *out = std::move(p);
  return Status::Ok();
}

}  // namespace intentnav::policy
