#include "intentnav/vlm/vlm_options.h"

#include <cstdlib>
#include <initializer_list>
#include <utility>

#include "intentnav/config/yaml_section.h"

namespace intentnav::vlm {
namespace {

template <typename E>
struct Named {
  const char* name;
  E value;
};

constexpr Named<Dialect> kDialects[] = {
    {"vllm", Dialect::kVllm},         {"vllm_guided", Dialect::kVllmGuided},
    {"lmdeploy", Dialect::kLmdeploy}, {"llamacpp", Dialect::kLlamacpp},
    {"sglang", Dialect::kSglang},     {"openai", Dialect::kOpenai}};
constexpr Named<LabelStyle> kLabelStyles[] = {{"id_token", LabelStyle::kIdToken},
                                              {"letter", LabelStyle::kLetter},
                                              {"number", LabelStyle::kNumber}};
constexpr Named<ImageFormat> kImageFormats[] = {{"jpeg", ImageFormat::kJpeg},
                                                {"png", ImageFormat::kPng}};
constexpr Named<LogLevel> kLogLevels[] = {{"debug", LogLevel::kDebug},
                                          {"info", LogLevel::kInfo},
                                          {"warn", LogLevel::kWarn},
                                          {"error", LogLevel::kError}};
constexpr Named<DecisionMode> kDecisions[] = {{"argmax", DecisionMode::kArgmax},
                                              {"sample", DecisionMode::kSample}};

Status Invalid(const char* key, const std::string& why) {
  return Status(StatusCode::kConfigInvalidValue, std::string("'vlm.") + key + "': " + why);
}

template <typename E, std::size_t N>
Status GetEnum(config::Section* s, const char* key, const Named<E> (&table)[N], E* value) {
  std::string text;
  bool given = s->Has(key);
  INTENTNAV_RETURN_IF_ERROR(s->Get(key, &text));
  if (!given) return Status::Ok();
  std::string names;
  for (const Named<E>& n : table) {
    if (text == n.name) {
      *value = n.value;
      return Status::Ok();
    }
    names += names.empty() ? n.name : std::string(", ") + n.name;
  }
  return Invalid(key, "expected one of " + names);
}

Status GetInt(config::Section* s, const char* key, int lo, int hi, int* value) {
  INTENTNAV_RETURN_IF_ERROR(s->Get(key, value));
  if (*value < lo || *value > hi) {
    return Invalid(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return Status::Ok();
}

// 0 (as it is) or a square side the encoders accept.
Status GetImageSize(config::Section* s, const char* key, int* value) {
  INTENTNAV_RETURN_IF_ERROR(s->Get(key, value));
  if (*value != 0 && (*value < 16 || *value > 2048)) {
    return Invalid(key, "must be 0 (as rendered) or in [16, 2048]");
  }
  return Status::Ok();
}

bool IsEnvName(const std::string& name) {
  if (name.empty() || name.size() > 64 || (name[0] >= '0' && name[0] <= '9')) return false;
  for (char c : name) {
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      return false;
  }
  return true;
}

bool IsPrintable(const std::string& text) {
  for (char c : text) {
    if (static_cast<unsigned char>(c) <= 0x20 || static_cast<unsigned char>(c) >= 0x7f)
      return false;
  }
  return true;
}

Status CheckEndpoint(const std::string& url) {
  if (url.empty()) return Invalid("endpoint", "is required (e.g. http://127.0.0.1:8000/v1)");
  const bool scheme = url.rfind("http://", 0) == 0 || url.rfind("https://", 0) == 0;
  if (!scheme || url.size() > 512 || !IsPrintable(url)) {
    return Invalid("endpoint", "expected an http:// or https:// URL without spaces");
  }
  return Status::Ok();
}

}  // namespace

const char* DialectName(Dialect d) {
  for (const Named<Dialect>& n : kDialects)
    if (n.value == d) return n.name;
  return "?";
}

const char* LabelStyleName(LabelStyle s) {
  for (const Named<LabelStyle>& n : kLabelStyles)
    if (n.value == s) return n.name;
  return "?";
}

Status ParseVlmOptions(const std::string& yaml_text, VlmOptions* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "options output is NULL");
  YAML::Node root;
  INTENTNAV_RETURN_IF_ERROR(config::LoadSingleDocument(yaml_text, &root));
  config::Section s(root, "vlm");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  VlmOptions o;
  INTENTNAV_RETURN_IF_ERROR(s.Get("endpoint", &o.endpoint));
  INTENTNAV_RETURN_IF_ERROR(s.Get("model", &o.model));
  INTENTNAV_RETURN_IF_ERROR(GetEnum(&s, "dialect", kDialects, &o.dialect));
  INTENTNAV_RETURN_IF_ERROR(s.Get("api_key_env", &o.api_key_env));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "connect_timeout_ms", 1, 60000, &o.connect_timeout_ms));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "timeout_ms", 1, 600000, &o.timeout_ms));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "retries", 0, 5, &o.retries));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "breaker_failures", 1, 1000, &o.breaker_failures));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "breaker_cooldown_ms", 0, 3600000, &o.breaker_cooldown_ms));
  INTENTNAV_RETURN_IF_ERROR(GetImageSize(&s, "bev_size", &o.bev_size));
  INTENTNAV_RETURN_IF_ERROR(GetImageSize(&s, "ego_size", &o.ego_size));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "jpeg_quality", 1, 100, &o.jpeg_quality));
  INTENTNAV_RETURN_IF_ERROR(GetEnum(&s, "ego_format", kImageFormats, &o.ego_format));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "image_cache", 0, 4096, &o.image_cache));
  INTENTNAV_RETURN_IF_ERROR(GetEnum(&s, "label_style", kLabelStyles, &o.label_style));
  INTENTNAV_RETURN_IF_ERROR(GetEnum(&s, "decision", kDecisions, &o.decision));
  INTENTNAV_RETURN_IF_ERROR(GetInt(&s, "top_logprobs", 0, 32, &o.top_logprobs));
  o.send_candidates = o.dialect != Dialect::kOpenai;  // OpenAI's API refuses unknown fields
  INTENTNAV_RETURN_IF_ERROR(s.Get("send_candidates", &o.send_candidates));
  INTENTNAV_RETURN_IF_ERROR(GetEnum(&s, "log_level", kLogLevels, &o.log_level));
  INTENTNAV_RETURN_IF_ERROR(s.Finish());
  INTENTNAV_RETURN_IF_ERROR(CheckEndpoint(o.endpoint));
  if (o.model.empty() || o.model.size() > 256 || !IsPrintable(o.model))
    return Invalid("model", "expected a non-empty name without spaces (at most 256 bytes)");
  if (!o.api_key_env.empty() && !IsEnvName(o.api_key_env))
    return Invalid("api_key_env", "expected an environment variable name ([A-Za-z_][A-Za-z0-9_]*)");
  while (!o.endpoint.empty() && o.endpoint.back() == '/') o.endpoint.pop_back();
  *out = std::move(o);
  return Status::Ok();
}

Status ResolveApiKey(const VlmOptions& options, std::string* key) {
  if (key == nullptr) return Status(StatusCode::kNullArgument, "key output is NULL");
  if (options.api_key_env.empty()) {
    key->clear();
    return Status::Ok();
  }
  const char* value = std::getenv(options.api_key_env.c_str());
  if (value == nullptr || value[0] == '\0') {
    return Invalid("api_key_env",
                   "the environment variable " + options.api_key_env + " is not set or empty");
  }
  *key = value;
  return Status::Ok();
}

}  // namespace intentnav::vlm
