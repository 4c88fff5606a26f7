#include "intentnav/vlm/http_client.h"

#include <curl/curl.h>

#include <algorithm>
#include <mutex>
#include <thread>
#include <utility>

namespace intentnav::vlm {
namespace {

// libcurl's global state, once per process (curl_global_init is not thread-safe before
// 7.84 and the module may be asked for several instances).
void InitCurlOnce() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

struct Sink {
  std::string* body;
  bool too_large = false;
};

size_t Write(char* data, size_t size, size_t count, void* user) {
  Sink* sink = static_cast<Sink*>(user);
  const std::size_t n = size * count;
  if (sink->body->size() + n > kMaxAnswerBytes) {
    sink->too_large = true;
    return 0;  // aborts the transfer (CURLE_WRITE_ERROR)
  }
  sink->body->append(data, n);
  return n;
}

TransportFault Classify(CURLcode code) {
  switch (code) {
    case CURLE_OK:
      return TransportFault::kNone;
    case CURLE_COULDNT_CONNECT:
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_COULDNT_RESOLVE_PROXY:
      return TransportFault::kConnect;
    case CURLE_OPERATION_TIMEDOUT:
      return TransportFault::kTimeout;
    case CURLE_GOT_NOTHING:
    case CURLE_RECV_ERROR:
    case CURLE_SEND_ERROR:
    case CURLE_PARTIAL_FILE:
      return TransportFault::kClosed;
    default:
      return TransportFault::kOther;
  }
}

bool Retryable(const HttpResponse& r) {
  return r.fault == TransportFault::kConnect ||
         (r.fault == TransportFault::kHttp && (r.status == 429 || r.status == 503));
}

struct Handle {
  CURL* curl = curl_easy_init();
  curl_slist* headers = nullptr;
  ~Handle() {
    curl_slist_free_all(headers);
    if (curl != nullptr) curl_easy_cleanup(curl);
  }
};

}  // namespace

const char* TransportFaultName(TransportFault f) {
  switch (f) {
    case TransportFault::kNone:
      return "none";
    case TransportFault::kConnect:
      return "cannot connect";
    case TransportFault::kTimeout:
      return "timed out";
    case TransportFault::kClosed:
      return "connection closed before a complete answer";
    case TransportFault::kHttp:
      return "HTTP error status";
    case TransportFault::kTooLarge:
      return "answer too large";
    case TransportFault::kOther:
      return "transfer failed";
  }
  return "?";
}

HttpClient::HttpClient(HttpClientOptions options) : options_(std::move(options)) { InitCurlOnce(); }

Status HttpClient::Perform(const std::string& path, const std::string* body, int timeout_ms,
                           HttpResponse* out) const {
  out->body.clear();
  out->status = 0;
  out->fault = TransportFault::kNone;
  ++out->attempts;
  Handle h;
  if (h.curl == nullptr) {
    out->fault = TransportFault::kOther;
    return Status(StatusCode::kOutOfMemory, "vlm: cannot create an HTTP handle");
  }
  const std::string url = options_.base_url + path;
  Sink sink{&out->body};
  CURL* c = h.curl;
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);  // threads: no SIGALRM for timeouts
  curl_easy_setopt(c, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS,
                   static_cast<long>(std::min(options_.connect_timeout_ms, timeout_ms)));
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, static_cast<long>(std::max(timeout_ms, 1)));
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, &Write);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &sink);
  curl_easy_setopt(c, CURLOPT_NOPROXY, "localhost,127.0.0.1,::1");
  h.headers = curl_slist_append(h.headers, "Accept: application/json");
  h.headers = curl_slist_append(h.headers, "Expect:");  // no 100-continue wait on big bodies
  std::string auth;
  if (!options_.api_key.empty()) {
    auth = "Authorization: Bearer " + options_.api_key;
    h.headers = curl_slist_append(h.headers, auth.c_str());
  }
  if (body != nullptr) {
    h.headers = curl_slist_append(h.headers, "Content-Type: application/json");
    curl_easy_setopt(c, CURLOPT_POST, 1L);
    curl_easy_setopt(c, CURLOPT_POSTFIELDS, body->data());
    curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body->size()));
  }
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, h.headers);
  const CURLcode code = curl_easy_perform(c);
  long status = 0;
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &status);
  out->status = status;
  if (sink.too_large) {
    out->fault = TransportFault::kTooLarge;
    return Status(StatusCode::kSelectorFailed, "vlm: the server's answer exceeds 1 MiB");
  }
  out->fault = Classify(code);
  switch (out->fault) {
    case TransportFault::kNone:
      break;
    case TransportFault::kTimeout:
      return Status(StatusCode::kTimeout, "vlm: the server did not answer " + path + " within " +
                                              std::to_string(timeout_ms) + " ms");
    default:
      return Status(StatusCode::kIo, "vlm: " + path + ": " + TransportFaultName(out->fault) + " (" +
                                         curl_easy_strerror(code) + ")");
  }
  if (status != 200) {
    out->fault = TransportFault::kHttp;
    return Status(StatusCode::kSelectorFailed,
                  "vlm: the server answered " + path + " with HTTP " + std::to_string(status));
  }
  return Status::Ok();
}

Status HttpClient::PostJson(const std::string& path, const std::string& body,
                            Clock::time_point deadline, HttpResponse* out) const {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "response output is NULL");
  out->attempts = 0;
  for (int attempt = 0;; ++attempt) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      out->fault = TransportFault::kTimeout;
      return Status(StatusCode::kTimeout, "vlm: no time left for " + path);
    }
    const Status s = Perform(path, &body, static_cast<int>(left), out);
    if (s.ok() || !Retryable(*out) || attempt >= options_.retries) return s;
    // A short pause before the retry, within the deadline: a server starting up or shedding
    // load gets a moment, and the decision still ends in time.
    const auto pause = std::chrono::milliseconds(50 * (attempt + 1));
    if (Clock::now() + pause >= deadline) return s;
    std::this_thread::sleep_for(pause);
  }
}

Status HttpClient::Get(const std::string& path, int timeout_ms, HttpResponse* out) const {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "response output is NULL");
  out->attempts = 0;
  return Perform(path, nullptr, timeout_ms, out);
}

}  // namespace intentnav::vlm
