#include "intentnav/vlm/candidate_labels.h"

namespace intentnav::vlm {
namespace {

constexpr const char* kIdInstruction =
    "Choose one candidate token. Output only one token in the form <id_k>.";

std::string IdToken(int k) { return "<id_" + std::to_string(k) + ">"; }

}  // namespace

std::vector<std::string> CandidateLabels(LabelStyle style, int n) {
  std::vector<std::string> labels;
  for (int k = 0; k < n && k < kMaxLabels; ++k) {
    switch (style) {
      case LabelStyle::kIdToken:
        labels.push_back(IdToken(k));
        break;
      case LabelStyle::kLetter:
        labels.emplace_back(1, static_cast<char>(k < 26 ? 'A' + k : 'a' + (k - 26)));
        break;
      case LabelStyle::kNumber:
        labels.push_back(std::to_string(k));
        break;
    }
  }
  return labels;
}

Status RelabelPrompt(const std::string& prompt, LabelStyle style, int n, std::string* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "prompt output is NULL");
  const std::size_t instruction = prompt.rfind(kIdInstruction);
  if (instruction == std::string::npos) {
    return Status(StatusCode::kInvalidArgument, "prompt has no appendix G output instruction");
  }
  if (style == LabelStyle::kIdToken) {
    *out = prompt;
    return Status::Ok();
  }
  const std::vector<std::string> labels = CandidateLabels(style, n);
  std::string text = prompt.substr(0, instruction);
  // Each token appears once, as "id_token=<id_k> "; the '>' keeps <id_1> from matching <id_10>.
  for (int k = 0; k < n; ++k) {
    const std::string token = "id_token=" + IdToken(k) + " ";
    const std::size_t at = text.find(token);
    if (at == std::string::npos) {
      return Status(StatusCode::kInvalidArgument,
                    "prompt has no candidate block for " + IdToken(k));
    }
    text.replace(at, token.size(), "id_token=" + labels[k] + " ");
  }
  std::string list;
  for (const std::string& l : labels) list += (list.empty() ? "" : ", ") + l;
  text += "Choose one candidate. Output only its id_token, one of: " + list + ".";
  text += prompt.substr(instruction + std::char_traits<char>::length(kIdInstruction));
  *out = std::move(text);
  return Status::Ok();
}

}  // namespace intentnav::vlm
