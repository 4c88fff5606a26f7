// The VLM selector's answer parser (vlm::ParseChatResponse) on arbitrary server answers. The
// first byte picks the label style and the second the number of active candidates (1..32);
// the rest is the HTTP body. Properties: an accepted answer names an active candidate and
// its softmax, when present, is one finite, non-negative probability per label summing to 1;
// a refused one is SELECTOR_FAILED with a fault and a short message.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "intentnav/vlm/candidate_labels.h"
#include "intentnav/vlm/chat_response.h"

namespace vlm = intentnav::vlm;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  intentnav::fuzz::FuzzInput in(data, size);
  const auto style = static_cast<vlm::LabelStyle>(in.U8() % 3);
  const int n = 1 + in.U8() % vlm::kMaxLabels;
  const std::string body(reinterpret_cast<const char*>(data) + (size - in.remaining()),
                         in.remaining());
  const std::vector<std::string> labels = vlm::CandidateLabels(style, n);
  vlm::ChatAnswer answer;
  vlm::AnswerFault fault = vlm::AnswerFault::kNone;
  const intentnav::Status s = vlm::ParseChatResponse(body, labels, &answer, &fault);
  if (!s.ok()) {
    if (s.code() != intentnav::StatusCode::kSelectorFailed || fault == vlm::AnswerFault::kNone ||
        s.message().size() > 300)
      std::abort();
    return 0;
  }
  if (answer.chosen < 0 || answer.chosen >= n || fault != vlm::AnswerFault::kNone) std::abort();
  if (!answer.softmax.empty()) {
    if (answer.softmax.size() != labels.size()) std::abort();
    double sum = 0.0;
    for (double p : answer.softmax) {
      if (!std::isfinite(p) || p < 0.0) std::abort();
      sum += p;
    }
    if (std::fabs(sum - 1.0) > 1e-9) std::abort();
  }
  return 0;
}
