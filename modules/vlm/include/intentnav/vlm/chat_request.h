// The one POST {endpoint}/chat/completions a decision sends: the appendix G prompt with the
// dialect's image markers, the BEV render (PNG) and each candidate's memory frame (JPEG) as
// data: URLs in prompt order, greedy decoding of a few tokens, logprobs, and the dialect's
// mechanism that constrains the answer to the active candidates' labels (docs/vlm.md).
#pragma once

#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/vlm/decision_input.h"
#include "intentnav/vlm/vlm_options.h"

namespace intentnav::vlm {

struct ChatRequest {
  std::string body;                 // JSON
  std::vector<std::string> labels;  // the active candidates' labels, in candidate order
  int images = 0;                   // image parts sent
  // Per candidate: the data URL encoded for this request from its pixels ("" when the
  // candidate had none, or came with image_url), for the caller's cache.
  std::vector<std::string> encoded;
};

// kInvalidArgument for no candidates, more than 32, or a prompt without the appendix G image
// slots (one <image_bev>, one <image_ego> per candidate block); image encoding errors as the
// codecs report them.
Status BuildChatRequest(const VlmOptions& options, const DecisionInput& input, ChatRequest* out);

// The answer constraint alone (tests and docs): the request's fields that restrict the
// answer to `labels` in `dialect`, as a JSON object text.
std::string ConstraintJson(Dialect dialect, const std::vector<std::string>& labels);

}  // namespace intentnav::vlm
