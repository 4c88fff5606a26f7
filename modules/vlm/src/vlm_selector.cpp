#include "intentnav/vlm/vlm_selector.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>

#include "intentnav/core/log.h"
#include "intentnav/vlm/chat_request.h"
#include "intentnav/vlm/chat_response.h"

namespace intentnav::vlm {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

uint64_t* TransportCounter(TransportFault f, VlmCounters* c) {
  switch (f) {
    case TransportFault::kConnect:
      return &c->connect_errors;
    case TransportFault::kTimeout:
      return &c->timeouts;
    case TransportFault::kClosed:
      return &c->closed;
    case TransportFault::kHttp:
      return &c->http_errors;
    default:
      return &c->other_transport;
  }
}

uint64_t* AnswerCounter(AnswerFault f, VlmCounters* c) {
  switch (f) {
    case AnswerFault::kServerError:
      return &c->server_errors;
    case AnswerFault::kEmpty:
      return &c->empty_answers;
    case AnswerFault::kRefusal:
      return &c->refusals;
    case AnswerFault::kUnknownLabel:
      return &c->unknown_labels;
    default:
      return &c->malformed;
  }
}

}  // namespace

VlmSelector::VlmSelector(VlmOptions options, std::string api_key)
    : options_(std::move(options)),
      http_(HttpClientOptions{options_.endpoint, std::move(api_key), options_.connect_timeout_ms,
                              options_.retries}),
      breaker_(options_.breaker_failures, std::chrono::milliseconds(options_.breaker_cooldown_ms)),
      images_(static_cast<std::size_t>(options_.image_cache)) {}

Status VlmSelector::Create(const VlmOptions& options, std::unique_ptr<VlmSelector>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "selector output is NULL");
  std::string key;
  INTENTNAV_RETURN_IF_ERROR(ResolveApiKey(options, &key));
  std::unique_ptr<VlmSelector> s(new VlmSelector(options, std::move(key)));
  s->Probe();
  *out = std::move(s);
  return Status::Ok();
}

void VlmSelector::Probe() const {
  HttpResponse r;
  const int timeout = std::min(options_.timeout_ms, options_.connect_timeout_ms + 1000);
  const Status s = http_.Get("/models", timeout, &r);
  if (s.ok()) {
    Log(LogLevel::kInfo, "vlm: the server at the configured endpoint answers /models");
  } else {
    Log(LogLevel::kWarn, s.message() +
                             "; decisions fail (and the fallback decides) until it "
                             "answers");
  }
}

Status VlmSelector::Select(const DecisionInput& input, std::vector<double>* probabilities) {
  if (probabilities == nullptr)
    return Status(StatusCode::kNullArgument, "probabilities output is NULL");
  const Clock::time_point start = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.decisions;
    last_ = StageSeconds{};  // until this decision is answered
  }
  if (!breaker_.Allow(start)) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.breaker_skips;
    return Status(StatusCode::kNotReady, "vlm: the server failed " +
                                             std::to_string(options_.breaker_failures) +
                                             " decisions in a row; not called again for " +
                                             std::to_string(options_.breaker_cooldown_ms) + " ms");
  }
  const Clock::time_point deadline = start + std::chrono::milliseconds(options_.timeout_ms);
  // Frames the host passed no pixels for because their URLs are cached (needs_image).
  DecisionInput in = input;
  uint64_t cached = 0, missing = 0;
  for (DecisionCandidate& c : in.candidates) {
    if (!c.image.empty() || c.image_id == 0) continue;
    if (images_.Find(c.image_id, &c.image_url)) {
      ++cached;
    } else {
      ++missing;
    }
  }
  ChatRequest request;
  const Status built = BuildChatRequest(options_, in, &request);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.cached_images += cached;
    counters_.missing_images += missing;
    if (!built.ok()) {
      ++counters_.request_errors;
      return built;
    }
  }
  for (std::size_t k = 0; k < in.candidates.size(); ++k) {
    if (!request.encoded[k].empty() && in.candidates[k].image_id != 0)
      images_.Insert(in.candidates[k].image_id, std::move(request.encoded[k]));
  }
  const Clock::time_point encoded = Clock::now();
  HttpResponse response;
  const Status sent = http_.PostJson("/chat/completions", request.body, deadline, &response);
  const Clock::time_point exchanged = Clock::now();
  if (!sent.ok()) {
    breaker_.RecordFailure(exchanged);
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.retries += response.attempts > 1 ? response.attempts - 1 : 0;
    ++*TransportCounter(response.fault, &counters_);
    return sent;
  }
  breaker_.RecordSuccess();
  ChatAnswer answer;
  AnswerFault fault = AnswerFault::kNone;
  const Status parsed = ParseChatResponse(response.body, request.labels, &answer, &fault);
  const Clock::time_point done = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.retries += response.attempts > 1 ? response.attempts - 1 : 0;
  if (!parsed.ok()) {
    ++*AnswerCounter(fault, &counters_);
    return parsed;
  }
  const std::size_t n = in.candidates.size();
  if (options_.decision == DecisionMode::kSample && answer.softmax.size() == n) {
    *probabilities = answer.softmax;
  } else {
    probabilities->assign(n, 0.0);
    (*probabilities)[answer.chosen] = 1.0;
  }
  ++counters_.answered;
  counters_.softmax_answers += answer.softmax.empty() ? 0 : 1;
  counters_.encode_seconds += Seconds(start, encoded);
  counters_.network_seconds += Seconds(encoded, exchanged);
  counters_.parse_seconds += Seconds(exchanged, done);
  last_ = StageSeconds{true, Seconds(start, encoded), Seconds(encoded, exchanged),
                       Seconds(exchanged, done)};
  if (LogEnabled(LogLevel::kDebug)) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "vlm: decision %llu: candidate %d of %zu, encode %.1f ms, server %.1f ms, "
                  "parse %.2f ms",
                  static_cast<unsigned long long>(counters_.decisions), answer.chosen, n,
                  1e3 * Seconds(start, encoded), 1e3 * Seconds(encoded, exchanged),
                  1e3 * Seconds(exchanged, done));
    Log(LogLevel::kDebug, line);
  }
  return Status::Ok();
}

std::string VlmSelector::Summary() const {
  const VlmCounters c = counters();
  const double n = c.answered > 0 ? static_cast<double>(c.answered) : 1.0;
  char line[256];
  std::snprintf(
      line, sizeof line,
      "vlm: %llu decisions, %llu answered, %llu failed (%llu timeouts, %llu connect, "
      "%llu HTTP, %llu refused answers, %llu skipped by the circuit breaker); mean "
      "encode %.1f ms, server %.1f ms, parse %.2f ms",
      static_cast<unsigned long long>(c.decisions), static_cast<unsigned long long>(c.answered),
      static_cast<unsigned long long>(c.failures()), static_cast<unsigned long long>(c.timeouts),
      static_cast<unsigned long long>(c.connect_errors),
      static_cast<unsigned long long>(c.http_errors),
      static_cast<unsigned long long>(c.malformed + c.server_errors + c.empty_answers + c.refusals +
                                      c.unknown_labels),
      static_cast<unsigned long long>(c.breaker_skips), 1e3 * c.encode_seconds / n,
      1e3 * c.network_seconds / n, 1e3 * c.parse_seconds / n);
  return line;
}

VlmCounters VlmSelector::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

StageSeconds VlmSelector::last_stages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_;
}

}  // namespace intentnav::vlm
