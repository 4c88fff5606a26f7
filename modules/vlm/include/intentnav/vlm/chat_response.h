// Reads a chat-completions answer: choices[0].message.content must be one of the active
// candidates' labels (trimmed; a JSON {"candidate": ...} object or string for JSON-schema
// answers). Where the answer's logprobs hold the labels' alternatives at the token that
// decides between them, the restricted softmax over the active labels comes with it (the
// paper's prediction over only the active ID tokens).
#pragma once

#include <string>
#include <vector>

#include "intentnav/core/status.h"

namespace intentnav::vlm {

// Why an answer was refused, for the selector's counters.
enum class AnswerFault {
  kNone,
  kMalformed,     // not JSON, or no choices[0].message.content string
  kServerError,   // a JSON {"error": ...} body
  kEmpty,         // an empty (or all-blank) answer
  kRefusal,       // message.refusal, or finish_reason content_filter
  kUnknownLabel,  // an answer that names no active candidate
};

struct ChatAnswer {
  int chosen = -1;              // candidate index
  std::vector<double> softmax;  // one per label when the logprobs cover them; else empty
};

// kSelectorFailed for every refused answer, `fault` saying which (messages quote at most a
// few escaped bytes of the answer). `out` is unchanged on error.
Status ParseChatResponse(const std::string& body, const std::vector<std::string>& labels,
                         ChatAnswer* out, AnswerFault* fault);

}  // namespace intentnav::vlm
