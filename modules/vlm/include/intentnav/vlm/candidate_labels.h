// The names candidates go by in the prompt and in the server's answer. The navigator's prompt
// names them with the paper's reserved tokens <id_0> .. <id_31>; a stock checkpoint has no
// such tokens, and "<id_12>" costs it several tokens, so the other styles rename them with
// short labels (one token each for letters) and restate the output instruction to match.
#pragma once

#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/vlm/vlm_options.h"

namespace intentnav::vlm {

constexpr int kMaxLabels = 32;  // the prompt's ID tokens

// n labels in candidate order: <id_k>, or A..Z then a..f, or 0..31.
std::vector<std::string> CandidateLabels(LabelStyle style, int n);

// The navigator's prompt with each candidate's <id_k> replaced by its label and the output
// instruction restated for the labels; the prompt itself for kIdToken. kInvalidArgument when
// the prompt lacks a candidate's token or the output instruction (not the appendix G layout).
Status RelabelPrompt(const std::string& prompt, LabelStyle style, int n, std::string* out);

}  // namespace intentnav::vlm
