#include "intentnav/runtime/selection_worker.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>

#include "intentnav/core/log.h"

namespace intentnav::runtime {

namespace {

using Clock = LatencyClock;

// One selection handed to the thread. The input is shared (read-only) with the worker, which
// keeps it for the fallback.
struct SelectionRequest {
  uint64_t id = 0, epoch = 0;
  std::shared_ptr<policy::Selector> selector;
  std::shared_ptr<const policy::SelectorInput> input;
};

struct SelectionResult {
  uint64_t id = 0, epoch = 0;
  Status status;
  std::vector<double> probabilities;
  double ms = 0.0;  // wall time of Select
  // The stages the selector reported for this Select (modules that talk to a server).
  std::optional<policy::SelectorTiming> timing;
};

// Validates a selector's answer for n candidates: the failure, or Ok.
Status CheckAnswer(const SelectionResult& res, std::size_t n, const std::string& name) {
  if (!res.status.ok()) {
    return Status(StatusCode::kSelectorFailed,
                  "selector '" + name + "' failed: " + res.status.message());
  }
  if (res.probabilities.size() != n) {
    return Status(StatusCode::kSelectorFailed,
                  "selector '" + name + "' returned " + std::to_string(res.probabilities.size()) +
                      " probabilities for " + std::to_string(n) + " candidates");
  }
  double sum = 0.0;
  for (double v : res.probabilities) {
    if (!std::isfinite(v) || v < 0.0) {
      return Status(StatusCode::kSelectorFailed,
                    "selector '" + name + "' returned an invalid distribution: " +
                        (std::isfinite(v) ? "negative probability" : "probability is not finite"));
    }
    sum += v;
  }
  if (std::fabs(sum - 1.0) > 1e-6) {
    return Status(StatusCode::kSelectorFailed,
                  "selector '" + name +
                      "' returned an invalid distribution: probabilities do not sum to 1 (" +
                      std::to_string(sum) + ")");
  }
  return Status::Ok();
}

}  // namespace

// Counters a detached (abandoned) thread may still update after the navigator is gone.
struct SelectionWorker::Counters {
  std::atomic<uint64_t> late_answers{0};
  std::atomic<uint64_t> hung_workers{0};
};

// What one thread shares with the navigator: its own mutex, so the thread never takes the
// navigator's lock and an abandoned one can outlive the navigator (shared_ptr).
struct SelectionWorker::Waiter::Channel {
  std::mutex mutex;
  std::condition_variable work_cv, done_cv;
  std::optional<SelectionRequest> pending;
  std::optional<SelectionResult> done;
  bool busy = false;       // Select is running
  bool stop = false;       // exit when free; an answer then is discarded
  bool abandoned = false;  // given up while busy (timeout or destruction)
};

namespace {

void ThreadLoop(const std::shared_ptr<SelectionWorker::Waiter::Channel>& ch,
                const std::function<void()>& on_late_answer) {
  std::unique_lock<std::mutex> lock(ch->mutex);
  for (;;) {
    ch->work_cv.wait(lock, [&] { return ch->stop || ch->pending.has_value(); });
    if (ch->stop) break;
    SelectionRequest req = std::move(*ch->pending);
    ch->pending.reset();
    ch->busy = true;
    lock.unlock();
    SelectionResult res;
    res.id = req.id;
    res.epoch = req.epoch;
    const auto t0 = Clock::now();
    try {
      res.status = req.selector->Select(*req.input, &res.probabilities);
    } catch (const std::exception& e) {
      res.status = Status(StatusCode::kSelectorFailed, std::string("selector threw: ") + e.what());
    } catch (...) {
      res.status = Status(StatusCode::kSelectorFailed, "selector threw an unknown exception");
    }
    res.ms = MsSince(t0);
    policy::SelectorTiming timing;
    if (res.status.ok() && req.selector->LastTiming(&timing)) res.timing = timing;
    req = SelectionRequest{};  // drop the selector and input outside the lock
    lock.lock();
    ch->busy = false;
    if (ch->abandoned) {
      on_late_answer();
      ch->done_cv.notify_all();
      break;
    }
    if (!ch->stop) ch->done = std::move(res);
    ch->done_cv.notify_all();
  }
}

}  // namespace

SelectionWorker::SelectionWorker(double timeout, uint32_t seed,
                                 std::shared_ptr<policy::Selector> fallback)
    : timeout_(timeout),
      fallback_(std::move(fallback)),
      rng_(seed),
      counters_(std::make_shared<Counters>()) {}

SelectionWorker::~SelectionWorker() { Shutdown(); }

Status SelectionWorker::EnsureStarted() {
  if (channel_) return Status::Ok();
  auto ch = std::make_shared<Channel>();
  try {
    const std::shared_ptr<Counters> c = counters_;
    thread_ = std::thread([ch, c] {
      ThreadLoop(ch, [&c] {
        c->late_answers.fetch_add(1);
        c->hung_workers.fetch_sub(1);
      });
    });
  } catch (const std::system_error& e) {
    return Status(StatusCode::kInternal,
                  std::string("cannot start the selector thread: ") + e.what());
  }
  channel_ = std::move(ch);
  return Status::Ok();
}

Status SelectionWorker::Submit(uint64_t id, uint64_t epoch, double now,
                               std::shared_ptr<policy::Selector> selector,
                               std::shared_ptr<const policy::SelectorInput> input) {
  if (!channel_) return Status(StatusCode::kInternal, "the selector thread is not running");
  SelectionRequest req;
  req.id = id;
  req.epoch = epoch;
  req.input = input;
  flight_selector_ = selector->name();
  req.selector = std::move(selector);
  last_input_ = std::move(input);
  in_flight_ = true;
  flight_id_ = id;
  flight_epoch_ = epoch;
  flight_stamp_ = now;
  ++stats_.requests;
  {
    std::lock_guard<std::mutex> lock(channel_->mutex);
    channel_->pending = std::move(req);
  }
  channel_->work_cv.notify_one();
  return Status::Ok();
}

// Gives the thread up: a running Select is left to finish on its detached thread, which then
// discards the answer and exits; a fresh thread starts on demand.
void SelectionWorker::Abandon() {
  if (!channel_) return;
  {
    std::lock_guard<std::mutex> lock(channel_->mutex);
    channel_->stop = true;
    channel_->pending.reset();
    channel_->done.reset();
    if (channel_->busy) {
      channel_->abandoned = true;
      counters_->hung_workers.fetch_add(1);
    }
  }
  channel_->work_cv.notify_all();
  channel_->done_cv.notify_all();
  if (thread_.joinable()) thread_.detach();
  channel_.reset();
}

void SelectionWorker::Drop() {
  if (!channel_) {
    in_flight_ = false;
    return;
  }
  std::lock_guard<std::mutex> lock(channel_->mutex);
  channel_->pending.reset();
  channel_->done.reset();
  if (!channel_->busy) in_flight_ = false;
}

// The asked selector failed (`failure`, kSelectorFailed or kTimeout): the fallback decides on
// the same input, or, without one, the failure is returned.
Status SelectionWorker::Fallback(const Status& failure, SelectionOutcome* out) {
  out->failed = true;
  out->failure = failure.message();
  if (!fallback_ || !last_input_) {
    Log(LogLevel::kWarn, "navigator: decision " + std::to_string(flight_id_) + ": " +
                             failure.message() + "; no fallback (selection.fallback none)");
    return failure;
  }
  std::vector<double> p;
  Status s;
  try {
    s = fallback_->Select(*last_input_, &p);
  } catch (const std::exception& e) {
    s = Status(StatusCode::kInternal, std::string("fallback threw: ") + e.what());
  }
  int chosen = -1;
  if (s.ok() && p.size() != last_input_->candidates.size())
    s = Status(StatusCode::kInternal, "fallback answered the wrong size");
  if (s.ok()) s = policy::Decide(p, &rng_, &chosen);
  if (!s.ok()) {
    Log(LogLevel::kError, "navigator: decision " + std::to_string(flight_id_) + ": " +
                              failure.message() + "; the fallback failed too: " + s.message());
    return Status(failure.code(), failure.message() + "; fallback '" + fallback_->name() +
                                      "' failed: " + s.message());
  }
  ++stats_.fallbacks;
  Log(LogLevel::kWarn, "navigator: decision " + std::to_string(flight_id_) + ": " +
                           failure.message() + "; decided by fallback '" + fallback_->name() + "'");
  out->decided = true;
  out->chosen = chosen;
  out->probabilities = std::move(p);
  out->selector = fallback_->name();
  out->by_fallback = true;
  return Status::Ok();
}

Status SelectionWorker::Resolve(double now, const PendingDecision& pending, SelectionOutcome* out,
                                LatencyStats* latency) {
  *out = SelectionOutcome{};
  if (!in_flight_ || !channel_) return Status::Ok();
  std::optional<SelectionResult> res;
  bool timed_out = false;
  {
    std::lock_guard<std::mutex> lock(channel_->mutex);
    if (channel_->done) {
      res = std::move(channel_->done);
      channel_->done.reset();
    } else if (timeout_ > 0.0 && now - flight_stamp_ > timeout_) {
      timed_out = true;
    }
  }
  if (res) {
    in_flight_ = false;
    latency->Add(LatencyModule::kSelection, res->ms);
    if (res->timing) {
      latency->Add(LatencyModule::kSelectorEncode, 1e3 * res->timing->encode_s);
      latency->Add(LatencyModule::kSelectorTransport, 1e3 * res->timing->transport_s);
      latency->Add(LatencyModule::kSelectorParse, 1e3 * res->timing->parse_s);
    }
    if (res->epoch != pending.epoch || !pending.exists || res->id != pending.id) {
      ++stats_.stale;
      return Status::Ok();
    }
    Status failure = CheckAnswer(*res, pending.candidates, flight_selector_);
    int chosen = -1;
    if (failure.ok()) {
      const Status d = policy::Decide(res->probabilities, &rng_, &chosen);
      if (!d.ok()) {
        failure = Status(
            StatusCode::kSelectorFailed,
            "selector '" + flight_selector_ + "' returned an invalid distribution: " + d.message());
      }
    }
    if (!failure.ok()) {
      if (!res->status.ok()) {
        ++stats_.errors;
      } else {
        ++stats_.invalid;
      }
      return Fallback(failure, out);
    }
    ++stats_.answered;
    out->decided = true;
    out->chosen = chosen;
    out->probabilities = std::move(res->probabilities);
    out->selector = flight_selector_;
    return Status::Ok();
  }
  if (!timed_out) return Status::Ok();
  Abandon();
  in_flight_ = false;
  if (flight_epoch_ != pending.epoch || !pending.exists || pending.id != flight_id_) {
    ++stats_.stale;
    return Status::Ok();
  }
  ++stats_.timeouts;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", timeout_);
  return Fallback(
      Status(StatusCode::kTimeout,
             "selector '" + flight_selector_ + "' did not answer within " + buf + " s (abandoned)"),
      out);
}

void SelectionWorker::Shutdown() {
  const std::shared_ptr<Channel> ch = channel_;
  if (!ch) return;
  bool busy = false;
  {
    std::unique_lock<std::mutex> lock(ch->mutex);
    ch->stop = true;
    ch->pending.reset();
    ch->work_cv.notify_all();
    const auto idle = [&] { return !ch->busy; };
    if (timeout_ > 0.0) {
      ch->done_cv.wait_for(lock, std::chrono::duration<double>(timeout_), idle);
    } else {
      ch->done_cv.wait(lock, idle);
    }
    busy = ch->busy;
    if (busy) {
      ch->abandoned = true;
      counters_->hung_workers.fetch_add(1);
    }
  }
  if (busy) {
    Log(LogLevel::kWarn, "navigator: destroyed while selector '" + flight_selector_ +
                             "' is still running; its thread is detached");
    thread_.detach();
  } else if (thread_.joinable()) {
    thread_.join();
  }
  channel_.reset();
}

SelectorStats SelectionWorker::stats() const {
  SelectorStats st = stats_;
  st.late_answers = counters_->late_answers.load();
  st.hung_workers = counters_->hung_workers.load();
  return st;
}

SelectionWorker::Waiter SelectionWorker::waiter() const {
  Waiter w;
  if (in_flight_) w.channel_ = channel_;
  return w;
}

Status SelectionWorker::Waiter::Wait(double timeout) const {
  if (!channel_) return Status::Ok();
  Channel& ch = *channel_;
  std::unique_lock<std::mutex> lock(ch.mutex);
  const bool idle = ch.done_cv.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
    return ch.stop || (!ch.pending.has_value() && !ch.busy);
  });
  if (!idle) return Status(StatusCode::kTimeout, "the selector is still running");
  return Status::Ok();
}

}  // namespace intentnav::runtime
