// The selector thread on its own: answers collected without waiting, garbage and failures
// handed to the fallback, the watchdog abandoning a hung selector (and counting its late
// answer), stale answers dropped.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "intentnav/runtime/selection_worker.h"

namespace intentnav::runtime {
namespace {

// Answers `answer` (or fails), optionally only once released.
class ScriptedSelector : public policy::Selector {
 public:
  explicit ScriptedSelector(std::vector<double> answer, bool fail = false)
      : answer_(std::move(answer)), fail_(fail) {}
  const char* name() const override { return "scripted"; }
  Status Select(const policy::SelectorInput&, std::vector<double>* p) override {
    std::unique_lock<std::mutex> lock(mutex_);
    entered_ = true;
    cv_.wait(lock, [&] { return released_; });
    ++calls_;
    if (fail_) return Status(StatusCode::kSelectorFailed, "scripted failure");
    *p = answer_;
    return Status::Ok();
  }
  void Hold() {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = false;
  }
  void Release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      released_ = true;
    }
    cv_.notify_all();
  }
  std::atomic<int> calls_{0};
  std::atomic<bool> entered_{false};  // Select has been called

 private:
  std::vector<double> answer_;
  bool fail_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool released_ = true;
};

std::shared_ptr<const policy::SelectorInput> Input(std::size_t n) {
  auto in = std::make_shared<policy::SelectorInput>();
  in->candidates.resize(n);
  return in;
}

PendingDecision Pending(uint64_t id, std::size_t n, uint64_t epoch = 0) {
  PendingDecision p;
  p.epoch = epoch;
  p.exists = true;
  p.id = id;
  p.candidates = n;
  return p;
}

// Resolves until decided or failed (the thread answers within a second here).
Status ResolveSoon(SelectionWorker* w, double now, const PendingDecision& p, SelectionOutcome* out,
                   LatencyStats* latency) {
  Status s;
  for (int i = 0; i < 1000 && w->in_flight(); ++i) {
    s = w->Resolve(now, p, out, latency);
    if (!w->in_flight()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return s;
}

TEST(SelectionWorker, CollectsTheAnswerWithoutWaiting) {
  SelectionWorker w(0.0, 1, nullptr);
  ASSERT_TRUE(w.EnsureStarted().ok());
  auto sel = std::make_shared<ScriptedSelector>(std::vector<double>{0.0, 1.0});
  sel->Hold();
  ASSERT_TRUE(w.Submit(1, 0, 0.0, sel, Input(2)).ok());
  LatencyStats latency;
  SelectionOutcome out;
  ASSERT_TRUE(w.Resolve(0.1, Pending(1, 2), &out, &latency).ok());
  EXPECT_FALSE(out.decided);  // still running: Resolve returned at once
  EXPECT_TRUE(w.in_flight());
  sel->Release();
  ASSERT_TRUE(w.waiter().Wait(5.0).ok());
  ASSERT_TRUE(ResolveSoon(&w, 0.2, Pending(1, 2), &out, &latency).ok());
  ASSERT_TRUE(out.decided);
  EXPECT_EQ(out.chosen, 1);
  EXPECT_EQ(out.selector, "scripted");
  EXPECT_FALSE(out.by_fallback);
  EXPECT_EQ(w.stats().requests, 1u);
  EXPECT_EQ(w.stats().answered, 1u);
}

TEST(SelectionWorker, GarbageAndFailuresGoToTheFallback) {
  auto fallback = std::make_shared<ScriptedSelector>(std::vector<double>{1.0, 0.0});
  SelectionWorker w(0.0, 1, fallback);
  ASSERT_TRUE(w.EnsureStarted().ok());
  LatencyStats latency;
  SelectionOutcome out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(w.Submit(1, 0, 0.0, std::make_shared<ScriptedSelector>(std::vector<double>{nan, 1.0}),
                       Input(2))
                  .ok());
  ASSERT_TRUE(ResolveSoon(&w, 0.1, Pending(1, 2), &out, &latency).ok());
  ASSERT_TRUE(out.decided);
  EXPECT_TRUE(out.by_fallback);
  EXPECT_TRUE(out.failed);
  EXPECT_NE(out.failure.find("not finite"), std::string::npos) << out.failure;
  EXPECT_EQ(out.chosen, 0);
  ASSERT_TRUE(
      w.Submit(2, 0, 1.0, std::make_shared<ScriptedSelector>(std::vector<double>{}, true), Input(2))
          .ok());
  ASSERT_TRUE(ResolveSoon(&w, 1.1, Pending(2, 2), &out, &latency).ok());
  EXPECT_TRUE(out.by_fallback);
  const SelectorStats st = w.stats();
  EXPECT_EQ(st.invalid, 1u);
  EXPECT_EQ(st.errors, 1u);
  EXPECT_EQ(st.fallbacks, 2u);
  EXPECT_EQ(st.answered, 0u);
}

TEST(SelectionWorker, WithoutFallbackTheFailureIsReturned) {
  SelectionWorker w(0.0, 1, nullptr);
  ASSERT_TRUE(w.EnsureStarted().ok());
  LatencyStats latency;
  SelectionOutcome out;
  ASSERT_TRUE(
      w.Submit(1, 0, 0.0, std::make_shared<ScriptedSelector>(std::vector<double>{0.5}), Input(2))
          .ok());
  const Status s = ResolveSoon(&w, 0.1, Pending(1, 2), &out, &latency);
  EXPECT_EQ(s.code(), StatusCode::kSelectorFailed);
  EXPECT_NE(s.message().find("1 probabilities for 2 candidates"), std::string::npos);
  EXPECT_FALSE(out.decided);
  EXPECT_TRUE(out.failed);
}

TEST(SelectionWorker, WatchdogAbandonsAHungSelectorAndCountsItsLateAnswer) {
  auto fallback = std::make_shared<ScriptedSelector>(std::vector<double>{0.0, 1.0});
  SelectionWorker w(2.0, 1, fallback);
  ASSERT_TRUE(w.EnsureStarted().ok());
  auto hung = std::make_shared<ScriptedSelector>(std::vector<double>{1.0, 0.0});
  hung->Hold();
  ASSERT_TRUE(w.Submit(1, 0, 10.0, hung, Input(2)).ok());
  // Abandoned while it runs (not while still queued, which would simply drop it).
  for (int i = 0; i < 5000 && !hung->entered_; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(hung->entered_);
  LatencyStats latency;
  SelectionOutcome out;
  ASSERT_TRUE(w.Resolve(12.0, Pending(1, 2), &out, &latency).ok());  // 2 s: not yet past
  EXPECT_FALSE(out.decided);
  const Status s = w.Resolve(12.01, Pending(1, 2), &out, &latency);  // navigator time, not wall
  EXPECT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(out.decided);
  EXPECT_TRUE(out.by_fallback);
  EXPECT_NE(out.failure.find("did not answer within 2.000 s"), std::string::npos) << out.failure;
  EXPECT_FALSE(w.in_flight());
  EXPECT_EQ(w.stats().timeouts, 1u);
  EXPECT_EQ(w.stats().hung_workers, 1u);
  // A fresh thread serves the next decision while the abandoned one is still blocked.
  EXPECT_EQ(w.Submit(2, 0, 13.0, fallback, Input(2)).code(), StatusCode::kInternal);
  ASSERT_TRUE(w.EnsureStarted().ok());
  ASSERT_TRUE(w.Submit(2, 0, 13.0, fallback, Input(2)).ok());
  ASSERT_TRUE(ResolveSoon(&w, 13.1, Pending(2, 2), &out, &latency).ok());
  EXPECT_TRUE(out.decided);
  hung->Release();
  for (int i = 0; i < 5000 && w.stats().late_answers == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(w.stats().late_answers, 1u);
  EXPECT_EQ(w.stats().hung_workers, 0u);
}

TEST(SelectionWorker, AnswersForAnotherDecisionOrEpisodeAreStale) {
  SelectionWorker w(0.0, 1, nullptr);
  ASSERT_TRUE(w.EnsureStarted().ok());
  LatencyStats latency;
  SelectionOutcome out;
  ASSERT_TRUE(
      w.Submit(1, 0, 0.0, std::make_shared<ScriptedSelector>(std::vector<double>{1.0}), Input(1))
          .ok());
  ASSERT_TRUE(ResolveSoon(&w, 0.1, Pending(1, 1, /*epoch=*/1), &out, &latency).ok());
  EXPECT_FALSE(out.decided);
  ASSERT_TRUE(
      w.Submit(2, 1, 0.0, std::make_shared<ScriptedSelector>(std::vector<double>{1.0}), Input(1))
          .ok());
  ASSERT_TRUE(ResolveSoon(&w, 0.1, Pending(3, 1, 1), &out, &latency).ok());
  EXPECT_FALSE(out.decided);
  EXPECT_EQ(w.stats().stale, 2u);
}

}  // namespace
}  // namespace intentnav::runtime
