#include "intentnav/vlm/chat_request.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>

#include "intentnav/vlm/candidate_labels.h"
#include "intentnav/vlm/image_data_url.h"

namespace intentnav::vlm {
namespace {

using nlohmann::json;

constexpr const char* kBevSlot = "<image_bev>";
constexpr const char* kEgoSlot = "<image_ego>";
constexpr const char* kCandidatesOpen = "<candidates>";
constexpr const char* kNoImage = "(no image)";

// The prompt cut at its image slots: text[0] <bev> text[1] <ego_0> ... <ego_n-1> text[n+1].
// The <image_ego> of the instruction's description line is fixed text, not a slot: the slots
// are the one <image_bev> and the <image_ego> of each candidate block, after <candidates>.
Status SplitAtSlots(const std::string& prompt, std::size_t n, std::vector<std::string>* text) {
  const std::size_t bev = prompt.find(kBevSlot);
  const std::size_t open = prompt.find(kCandidatesOpen);
  if (bev == std::string::npos || open == std::string::npos || open < bev) {
    return Status(StatusCode::kInvalidArgument,
                  "prompt has no <image_bev> before <candidates> (not the appendix G layout)");
  }
  text->clear();
  text->push_back(prompt.substr(0, bev));
  std::size_t from = bev + std::char_traits<char>::length(kBevSlot);
  std::size_t search = open;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t at = prompt.find(kEgoSlot, search);
    if (at == std::string::npos) {
      return Status(StatusCode::kInvalidArgument,
                    "prompt has fewer candidate <image_ego> slots than candidates");
    }
    text->push_back(prompt.substr(from, at - from));
    from = at + std::char_traits<char>::length(kEgoSlot);
    search = from;
  }
  if (prompt.find(kEgoSlot, search) != std::string::npos) {
    return Status(StatusCode::kInvalidArgument,
                  "prompt has more candidate <image_ego> slots than candidates");
  }
  text->push_back(prompt.substr(from));
  return Status::Ok();
}

std::string RegexAlternatives(const std::vector<std::string>& labels) {
  std::string re = "(";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (i > 0) re += '|';
    for (char c : labels[i]) {
      if (std::string("\\^$.|?*+()[]{}").find(c) != std::string::npos) re += '\\';
      re += c;
    }
  }
  return re + ")";
}

std::string GbnfAlternatives(const std::vector<std::string>& labels) {
  std::string g = "root ::= ";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (i > 0) g += " | ";
    g += '"';
    for (char c : labels[i]) {
      if (c == '"' || c == '\\') g += '\\';
      g += c;
    }
    g += '"';
  }
  return g;
}

json Constraint(Dialect dialect, const std::vector<std::string>& labels) {
  switch (dialect) {
    case Dialect::kVllm:
      return {{"structured_outputs", {{"choice", labels}}}};
    case Dialect::kVllmGuided:
      return {{"guided_choice", labels}};
    case Dialect::kLmdeploy:
      return {{"response_format",
               {{"type", "regex_schema"}, {"regex_schema", RegexAlternatives(labels)}}}};
    case Dialect::kLlamacpp:
      return {{"grammar", GbnfAlternatives(labels)}};
    case Dialect::kSglang:
      return {{"regex", RegexAlternatives(labels)}};
    case Dialect::kOpenai:
      return {{"response_format",
               {{"type", "json_schema"},
                {"json_schema",
                 {{"name", "candidate"},
                  {"strict", true},
                  {"schema",
                   {{"type", "object"},
                    {"properties", {{"candidate", {{"type", "string"}, {"enum", labels}}}}},
                    {"required", {"candidate"}},
                    {"additionalProperties", false}}}}}}}};
  }
  return json::object();
}

json ImagePart(std::string url) {
  return {{"type", "image_url"}, {"image_url", {{"url", std::move(url)}}}};
}
json TextPart(std::string text) { return {{"type", "text"}, {"text", std::move(text)}}; }

json FiniteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The extension a stock server ignores and the project's own server reads: what the learned
// selector feeds its model besides the pixels (the geometry the prompt does not carry).
json CandidateExtension(const DecisionInput& in, const std::vector<std::string>& labels,
                        const std::vector<bool>& has_image) {
  json list = json::array();
  for (std::size_t k = 0; k < in.candidates.size(); ++k) {
    const DecisionCandidate& c = in.candidates[k];
    list.push_back({{"label", labels[k]},
                    {"type", c.target ? "target" : "frontier"},
                    {"followed", c.followed},
                    {"world", {c.x, c.y}},
                    {"feature", {c.feature[0], c.feature[1], c.feature[2]}},
                    {"geodesic", FiniteOrNull(c.geodesic)},
                    {"trajectory_distance", FiniteOrNull(c.trajectory_distance)},
                    {"has_image", bool(has_image[k])}});
  }
  return list;
}

// Markers that stand in the text for the image parts that follow it.
const char* InlineMarker(Dialect d) {
  switch (d) {
    case Dialect::kVllm:
    case Dialect::kVllmGuided:
      return "<image>";
    case Dialect::kLmdeploy:
      return "<IMAGE_TOKEN>";
    default:
      return nullptr;  // interleaved parts, or images first (SGLang)
  }
}

}  // namespace

std::string ConstraintJson(Dialect dialect, const std::vector<std::string>& labels) {
  return Constraint(dialect, labels).dump();
}

Status BuildChatRequest(const VlmOptions& o, const DecisionInput& in, ChatRequest* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "request output is NULL");
  const std::size_t n = in.candidates.size();
  if (n == 0 || n > static_cast<std::size_t>(kMaxLabels)) {
    return Status(StatusCode::kInvalidArgument, "a decision needs 1 to 32 candidates");
  }
  const int count = static_cast<int>(n);
  std::string prompt;
  INTENTNAV_RETURN_IF_ERROR(RelabelPrompt(in.prompt, o.label_style, count, &prompt));
  std::vector<std::string> text;
  INTENTNAV_RETURN_IF_ERROR(SplitAtSlots(prompt, n, &text));

  // Slot 0 is the BEV, slot k + 1 candidate k's frame (an empty one is said in words).
  std::vector<std::string> urls(n + 1);
  if (in.bev.empty()) return Status(StatusCode::kInvalidArgument, "decision without a BEV render");
  INTENTNAV_RETURN_IF_ERROR(
      ImageDataUrl(in.bev, ImageFormat::kPng, o.bev_size, o.jpeg_quality, &urls[0]));
  std::vector<std::string> encoded(n);
  std::vector<bool> has_image(n);
  for (std::size_t k = 0; k < n; ++k) {
    const DecisionCandidate& c = in.candidates[k];
    if (!c.image_url.empty()) {
      urls[k + 1] = c.image_url;
    } else if (!c.image.empty()) {
      INTENTNAV_RETURN_IF_ERROR(
          ImageDataUrl(c.image, o.ego_format, o.ego_size, o.jpeg_quality, &urls[k + 1]));
      encoded[k] = urls[k + 1];
    }
    has_image[k] = !urls[k + 1].empty();
  }

  json content = json::array();
  std::string joined = text[0];
  int images = 0;
  const char* marker = InlineMarker(o.dialect);
  for (std::size_t slot = 0; slot <= n; ++slot) {
    const bool has = !urls[slot].empty();
    if (!has) {
      joined += kNoImage;
    } else if (marker != nullptr) {
      joined += marker;
    } else if (o.dialect == Dialect::kSglang) {
      joined += "Image-" + std::to_string(images + 1);
    } else {  // interleaved: the text so far, then the image in its place
      content.push_back(TextPart(std::move(joined)));
      joined.clear();
    }
    if (has) {
      content.push_back(ImagePart(std::move(urls[slot])));
      ++images;
    }
    joined += text[slot + 1];
  }
  if (marker != nullptr) {
    content.insert(content.begin(), TextPart(std::move(joined)));  // the text part comes first
  } else {
    content.push_back(TextPart(std::move(joined)));  // after the images (SGLang) or the last one
  }

  ChatRequest r;
  r.labels = CandidateLabels(o.label_style, count);
  r.images = images;
  r.encoded = std::move(encoded);
  json body = {{"model", o.model},
               {"messages", {{{"role", "user"}, {"content", std::move(content)}}}},
               {"temperature", 0},
               {"max_tokens", o.dialect == Dialect::kOpenai           ? 16
                              : o.label_style == LabelStyle::kIdToken ? 8
                                                                      : 4},
               {"stream", false}};
  const int top = std::min(o.top_logprobs, o.dialect == Dialect::kOpenai ? 20 : 32);
  if (top > 0) {
    body["logprobs"] = true;
    body["top_logprobs"] = top;
  }
  body.update(Constraint(o.dialect, r.labels));
  if (o.send_candidates) {
    body["intentnav_candidates"] = CandidateExtension(in, r.labels, has_image);
    body["intentnav_state"] = {
        {"goal", in.goal}, {"agent", {in.agent_x, in.agent_y}}, {"yaw", in.agent_yaw}};
  }
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);  // never throws
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace intentnav::vlm
