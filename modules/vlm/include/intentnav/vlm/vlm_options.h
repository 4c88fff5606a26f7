// The `vlm:` section of a navigator configuration: where the VLM server is, how to talk to it
// and how long to wait. The module receives the section as YAML text (options_yaml) and
// refuses any key it does not know. The API key is never part of the file: api_key_env names
// the environment variable that holds it.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/core/log.h"
#include "intentnav/core/status.h"
#include "intentnav/vlm/image_data_url.h"

namespace intentnav::vlm {

// How the server marks images in the prompt and constrains the answer (docs/vlm.md).
enum class Dialect {
  kVllm,        // <image> markers in one text part; structured_outputs.choice
  kVllmGuided,  // the same with guided_choice, for vLLM before 0.12 (no structured_outputs)
  kLmdeploy,    // <IMAGE_TOKEN> markers in the first text part; response_format regex_schema
  kLlamacpp,    // text and image parts interleaved; GBNF grammar
  kSglang,      // images before the text, referred to as Image-k; regex
  kOpenai,      // text and image parts interleaved; response_format JSON schema with an enum
};

// How candidates are named in the prompt and the answer.
enum class LabelStyle {
  kIdToken,  // <id_k>, the paper's reserved output tokens (a fine-tune that has them)
  kLetter,   // A .. Z, then a .. f: one token each in the common tokenizers
  kNumber,   // 0 .. 31: "12" is two tokens in Qwen2.5-based tokenizers (docs/vlm.md)
};

// What the selector hands the navigator.
enum class DecisionMode {
  kArgmax,  // probability 1 on the server's answer (the paper decodes one token greedily)
  kSample,  // the restricted softmax over the labels' logprobs, drawn by the navigator
};

struct VlmOptions {
  std::string endpoint;             // base URL, e.g. http://127.0.0.1:8000/v1 (required)
  std::string model = "intentnav";  // the request's "model"
  Dialect dialect = Dialect::kVllm;
  std::string api_key_env;  // name of the variable holding the bearer token; "" = none
  int connect_timeout_ms = 1000;
  int timeout_ms = 5000;     // one decision, retries included
  int retries = 1;           // extra attempts after a refused connection, 429 or 503
  int breaker_failures = 3;  // consecutive failed decisions that open the circuit
  int breaker_cooldown_ms = 30000;
  int bev_size = 448;  // px, square; 0: the render as it is
  int ego_size = 0;    // px, square; 0: the memory frame as it is
  int jpeg_quality = 90;
  // Memory frames as JPEG (what servers expect, small) or PNG (lossless: the server sees the
  // host's pixels, e.g. to check a remote model against the same model in process).
  ImageFormat ego_format = ImageFormat::kJpeg;
  int image_cache = 64;  // memory frames whose data URLs are kept (0: none)
  LabelStyle label_style = LabelStyle::kIdToken;
  DecisionMode decision = DecisionMode::kArgmax;
  int top_logprobs = 20;
  bool send_candidates = true;  // the intentnav_candidates extension field (docs/vlm.md)
  // The module logs to stderr on its own (the host's log callback does not reach a module):
  // the least severe level it writes, for all its instances.
  LogLevel log_level = LogLevel::kWarn;
};

const char* DialectName(Dialect d);
const char* LabelStyleName(LabelStyle s);

// Parses the section's YAML text ("" or null: all defaults, which fail for lack of an
// endpoint). kConfigUnknownKey names an unknown key, kConfigInvalidValue a bad value,
// kConfigParse malformed YAML; `out` is unchanged on error.
Status ParseVlmOptions(const std::string& yaml_text, VlmOptions* out);

// The API key: the value of the variable api_key_env names ("" when api_key_env is "").
// kConfigInvalidValue when the variable is named but not set or empty; the message names
// the variable, never a value.
Status ResolveApiKey(const VlmOptions& options, std::string* key);

}  // namespace intentnav::vlm
