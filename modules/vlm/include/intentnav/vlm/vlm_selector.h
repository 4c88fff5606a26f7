// The VLM selector: one chat-completions call per decision to an OpenAI-compatible server
// (vLLM, LMDeploy, llama-server, SGLang, or the project's intentnav-serve), its answer
// checked against the active candidates. Every failure is a status (the navigator's
// fallback then decides) and a counter; a decision never outlives timeout_ms by more than
// libcurl's granularity, and a server that keeps failing is left alone for a cooldown.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/vlm/circuit_breaker.h"
#include "intentnav/vlm/decision_input.h"
#include "intentnav/vlm/http_client.h"
#include "intentnav/vlm/image_url_cache.h"
#include "intentnav/vlm/vlm_options.h"

namespace intentnav::vlm {

// One answered decision's stages, s.
struct StageSeconds {
  bool valid = false;
  double encode = 0.0, transport = 0.0, parse = 0.0;
};

struct VlmCounters {
  uint64_t decisions = 0;        // Select calls
  uint64_t answered = 0;         // decisions the server's answer decided
  uint64_t softmax_answers = 0;  // ... of which with logprobs over the labels
  uint64_t retries = 0;          // extra HTTP attempts
  uint64_t cached_images = 0;    // memory frames sent from the URL cache
  uint64_t missing_images = 0;   // frames neither passed nor cached (sent as "no image")
  // Failures, one counter each (a decision counts in one).
  uint64_t request_errors = 0;  // the request could not be built (bad prompt, image)
  uint64_t connect_errors = 0;
  uint64_t timeouts = 0;
  uint64_t closed = 0;  // connection closed mid-answer
  uint64_t http_errors = 0;
  uint64_t other_transport = 0;  // other libcurl errors, answers over 1 MiB
  uint64_t malformed = 0;
  uint64_t server_errors = 0;  // a JSON error body with HTTP 200
  uint64_t empty_answers = 0;
  uint64_t refusals = 0;
  uint64_t unknown_labels = 0;
  uint64_t breaker_skips = 0;  // decisions refused at once while the circuit was open
  // Latency split of the answered decisions, summed (s): building the request (image
  // encoding), the HTTP exchange (network and server), reading the answer.
  double encode_seconds = 0.0;
  double network_seconds = 0.0;
  double parse_seconds = 0.0;

  uint64_t failures() const {
    return request_errors + connect_errors + timeouts + closed + http_errors + other_transport +
           malformed + server_errors + empty_answers + refusals + unknown_labels + breaker_skips;
  }
};

class VlmSelector {
 public:
  // Resolves the API key (api_key_env) and probes {endpoint}/models once, logging the result;
  // an unreachable server is a warning, not an error (it may start later).
  static Status Create(const VlmOptions& options, std::unique_ptr<VlmSelector>* out);

  // One probability per candidate (one-hot on the answer, or the restricted softmax with
  // decision: sample). Errors: kTimeout, kIo (cannot connect, connection closed),
  // kSelectorFailed (HTTP error, a refused answer), kNotReady (circuit open),
  // kInvalidArgument (a prompt without the appendix G layout).
  Status Select(const DecisionInput& input, std::vector<double>* probabilities);

  // Whether the host must decode frame `image_id` for the next decision (0 for a cached one).
  bool NeedsImage(uint64_t image_id) const { return image_id == 0 || !images_.Contains(image_id); }

  VlmCounters counters() const;
  // The stages of the latest Select that the server's answer decided (valid false after a
  // failed one).
  StageSeconds last_stages() const;
  const VlmOptions& options() const { return options_; }

  // One line: decisions, answers, failures, and the mean latency split of the answered ones.
  // The module logs it (info) when the instance is destroyed.
  std::string Summary() const;

 private:
  VlmSelector(VlmOptions options, std::string api_key);
  void Probe() const;

  const VlmOptions options_;
  const HttpClient http_;
  CircuitBreaker breaker_;
  mutable ImageUrlCache images_;
  mutable std::mutex mutex_;  // counters_: an abandoned call may still be finishing
  VlmCounters counters_;
  StageSeconds last_;
};

}  // namespace intentnav::vlm
