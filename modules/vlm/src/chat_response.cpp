#include "intentnav/vlm/chat_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <nlohmann/json.hpp>

#include "intentnav/config/echo.h"

namespace intentnav::vlm {
namespace {

using nlohmann::json;

constexpr std::size_t kEcho = 24;  // bytes of an answer a message may quote

Status Refuse(AnswerFault why, AnswerFault* fault, const std::string& message) {
  if (fault != nullptr) *fault = why;
  return Status(StatusCode::kSelectorFailed, "vlm: " + message);
}

std::string Trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return std::string();
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

const json* Member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

// The label inside a JSON-schema answer ({"candidate": "A"} or "A"); `text` otherwise.
bool UnwrapJsonAnswer(const std::string& text, std::string* label) {
  if (text.empty() || (text[0] != '{' && text[0] != '"')) {
    *label = text;
    return true;
  }
  const json j = json::parse(text, nullptr, false);
  if (j.is_string()) {
    *label = j.get<std::string>();
    return true;
  }
  const json* c = Member(j, "candidate");
  if (c == nullptr || !c->is_string()) return false;
  *label = c->get<std::string>();
  return true;
}

// Where the label begins in the raw content: after leading blanks, or inside the quotes of a
// JSON answer (after its "candidate" key).
std::size_t LabelStart(const std::string& raw, const std::string& label) {
  const std::size_t first = raw.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return first;
  if (raw[first] != '{' && raw[first] != '"') return first;
  const std::size_t key = raw.find("\"candidate\"");
  const std::size_t at = raw.find('"' + label + '"', key == std::string::npos ? first : key + 11);
  return at == std::string::npos ? at : at + 1;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

// The restricted softmax over the labels from the answer's token logprobs: at the first token
// of the label that tells the labels apart, each alternative that names exactly one label
// gives that label its logprob; labels no alternative names get 0. Empty when the chosen
// label gets none (a label split across several tokens it shares with others, no logprobs,
// or the label not starting on a token boundary).
std::vector<double> RestrictedSoftmax(const json& choice, const std::string& content,
                                      std::size_t start, const std::vector<std::string>& labels,
                                      int chosen) {
  const std::size_t n = labels.size();
  if (n == 1) return {1.0};
  const json* logprobs = Member(choice, "logprobs");
  const json* tokens = logprobs != nullptr ? Member(*logprobs, "content") : nullptr;
  if (tokens == nullptr || !tokens->is_array()) return {};
  if (start == std::string::npos) return {};
  std::size_t pos = 0;
  for (const json& t : *tokens) {
    const json* tok = Member(t, "token");
    if (tok == nullptr || !tok->is_string()) return {};
    const std::string text = tok->get<std::string>();
    if (pos < start) {  // before the label (blanks, a JSON key)
      pos += text.size();
      if (pos > start) return {};
      continue;
    }
    const std::string before = content.substr(start, pos - start);
    const std::string with = before + text;
    std::size_t remaining = 0;
    for (const std::string& l : labels) remaining += StartsWith(l, with) ? 1 : 0;
    if (remaining == n) {  // this token does not tell the labels apart yet
      pos += text.size();
      continue;
    }
    std::vector<double> lp(n, -std::numeric_limits<double>::infinity());
    std::vector<std::pair<std::string, double>> alternatives;
    if (const json* v = Member(t, "logprob"); v != nullptr && v->is_number())
      alternatives.emplace_back(text, v->get<double>());
    if (const json* top = Member(t, "top_logprobs"); top != nullptr && top->is_array()) {
      for (const json& a : *top) {
        const json* at = Member(a, "token");
        const json* av = Member(a, "logprob");
        if (at != nullptr && at->is_string() && av != nullptr && av->is_number())
          alternatives.emplace_back(at->get<std::string>(), av->get<double>());
      }
    }
    for (const auto& [alt, value] : alternatives) {
      const std::string hyp = before + alt;
      int named = -1, count = 0;
      for (std::size_t k = 0; k < n; ++k) {
        if (StartsWith(labels[k], hyp)) {
          named = static_cast<int>(k);
          ++count;
        }
      }
      if (count == 1 && std::isfinite(value)) lp[named] = std::max(lp[named], value);
    }
    if (!std::isfinite(lp[chosen])) return {};
    const double mx = *std::max_element(lp.begin(), lp.end());
    std::vector<double> p(n, 0.0);
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (std::isfinite(lp[k])) p[k] = std::exp(lp[k] - mx);
      sum += p[k];
    }
    for (double& v : p) v /= sum;
    return p;
  }
  return {};
}

}  // namespace

Status ParseChatResponse(const std::string& body, const std::vector<std::string>& labels,
                         ChatAnswer* out, AnswerFault* fault) {
  if (fault != nullptr) *fault = AnswerFault::kNone;
  if (out == nullptr) return Status(StatusCode::kNullArgument, "answer output is NULL");
  const json root = json::parse(body, nullptr, false);
  if (root.is_discarded() || !root.is_object()) {
    return Refuse(AnswerFault::kMalformed, fault, "the server's answer is not a JSON object");
  }
  if (const json* error = Member(root, "error"); error != nullptr && !error->is_null()) {
    const json* m = Member(*error, "message");
    const std::string text = m != nullptr && m->is_string() ? m->get<std::string>()
                             : error->is_string()           ? error->get<std::string>()
                                                            : std::string("(no message)");
    return Refuse(AnswerFault::kServerError, fault,
                  "the server answered an error: " + config::Echo(text, 80));
  }
  const json* choices = Member(root, "choices");
  if (choices == nullptr || !choices->is_array() || choices->empty()) {
    return Refuse(AnswerFault::kMalformed, fault, "the server's answer has no choices");
  }
  const json& choice = (*choices)[0];
  const json* message = Member(choice, "message");
  if (message == nullptr || !message->is_object()) {
    return Refuse(AnswerFault::kMalformed, fault, "the server's answer has no message");
  }
  const json* refusal = Member(*message, "refusal");
  const json* finish = Member(choice, "finish_reason");
  if ((refusal != nullptr && refusal->is_string() && !refusal->get<std::string>().empty()) ||
      (finish != nullptr && finish->is_string() && *finish == "content_filter")) {
    return Refuse(AnswerFault::kRefusal, fault, "the model refused to answer");
  }
  const json* content = Member(*message, "content");
  if (content != nullptr && !content->is_null() && !content->is_string()) {
    return Refuse(AnswerFault::kMalformed, fault, "the answer's content is not a string");
  }
  const std::string raw =
      content != nullptr && content->is_string() ? content->get<std::string>() : std::string();
  const std::string text = Trim(raw);
  if (text.empty()) return Refuse(AnswerFault::kEmpty, fault, "the model gave an empty answer");
  std::string label;
  if (!UnwrapJsonAnswer(text, &label)) {
    return Refuse(AnswerFault::kUnknownLabel, fault,
                  "the answer " + config::Echo(text, kEcho) + " has no 'candidate' string");
  }
  label = Trim(label);
  const auto it = std::find(labels.begin(), labels.end(), label);
  if (it == labels.end()) {
    return Refuse(AnswerFault::kUnknownLabel, fault,
                  "the answer " + config::Echo(label, kEcho) + " names no active candidate (" +
                      std::to_string(labels.size()) + " active)");
  }
  ChatAnswer a;
  a.chosen = static_cast<int>(it - labels.begin());
  a.softmax = RestrictedSoftmax(choice, raw, LabelStart(raw, label), labels, a.chosen);
  *out = std::move(a);
  return Status::Ok();
}

}  // namespace intentnav::vlm
