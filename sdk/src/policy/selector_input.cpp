// The input check every selector relies on; compiled into the core and into selector
// modules built from this tree (the learned one), which check their input the same way.
#include <cmath>
#include <string>

#include "intentnav/policy/selector.h"

namespace intentnav::policy {

Status ValidateSelectorInput(const SelectorInput& in) {
  if (in.candidates.empty())
    return Status(StatusCode::kInvalidArgument, "no candidates to select from");
  if (in.candidates.size() > static_cast<std::size_t>(kMaxCandidateIds)) {
    return Status(StatusCode::kInvalidArgument, "more than 32 candidates");
  }
  if (!in.agent.allFinite() || !std::isfinite(in.agent_yaw)) {
    return Status(StatusCode::kNonFinite, "agent pose is not finite");
  }
  for (std::size_t i = 0; i < in.candidates.size(); ++i) {
    const SelectorCandidate& c = in.candidates[i];
    if (!c.world.allFinite() || !std::isfinite(c.feature[0]) || !std::isfinite(c.feature[1]) ||
        !std::isfinite(c.feature[2]) || std::isinf(c.geodesic)) {
      return Status(StatusCode::kNonFinite, "candidate " + std::to_string(i) + " is not finite");
    }
    if (c.type == CandidateType::kTarget && i + 1 != in.candidates.size()) {
      return Status(StatusCode::kInvalidArgument, "the target must be the last candidate");
    }
  }
  return Status::Ok();
}

}  // namespace intentnav::policy
