// The selector's HTTP over libcurl: one request at a time per call (a fresh easy handle, so
// a call the navigator's watchdog abandoned never shares state with the next), a connect
// timeout and a total deadline, and bounded retries on a refused connection, 429 and 503
// while the deadline leaves time. Nothing here blocks past the deadline or throws.
#pragma once

#include <chrono>
#include <string>

#include "intentnav/core/status.h"

namespace intentnav::vlm {

enum class TransportFault {
  kNone,
  kConnect,   // refused or unreachable, after the retries
  kTimeout,   // the deadline passed (connecting, waiting or reading)
  kClosed,    // the server closed the connection before a complete answer
  kHttp,      // an HTTP status other than 200 (after the retries for 429 / 503)
  kTooLarge,  // an answer over kMaxAnswerBytes
  kOther,     // anything else libcurl reports
};

const char* TransportFaultName(TransportFault f);

struct HttpResponse {
  long status = 0;  // HTTP status of the last attempt; 0 when none answered
  std::string body;
  int attempts = 0;
  TransportFault fault = TransportFault::kNone;
};

constexpr std::size_t kMaxAnswerBytes = std::size_t{1} << 20;

struct HttpClientOptions {
  std::string base_url;  // without a trailing '/'
  std::string api_key;   // bearer token; "" for none
  int connect_timeout_ms = 1000;
  int retries = 1;
};

class HttpClient {
 public:
  using Clock = std::chrono::steady_clock;

  explicit HttpClient(HttpClientOptions options);

  // POST base_url + path with a JSON body until `deadline`. OK only for HTTP 200; otherwise
  // kTimeout, kIo (connection refused, closed, unreachable) or kSelectorFailed (an HTTP
  // error status), with `out->fault` saying which and `out->body` what the server sent.
  Status PostJson(const std::string& path, const std::string& body, Clock::time_point deadline,
                  HttpResponse* out) const;

  // GET base_url + path, one attempt, `timeout_ms` in all (the start-up health probe).
  Status Get(const std::string& path, int timeout_ms, HttpResponse* out) const;

 private:
  Status Perform(const std::string& path, const std::string* body, int timeout_ms,
                 HttpResponse* out) const;

  HttpClientOptions options_;
};

}  // namespace intentnav::vlm
