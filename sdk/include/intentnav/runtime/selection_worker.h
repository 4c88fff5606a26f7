// SelectionWorker: the Navigator's candidate selector, run off the caller's thread. A decision
// is handed over (Submit) and collected later (Resolve) so that Navigator::Update never waits
// for a selector, however slow (a VLM round trip) or hung it is.
//
// Contract, kept from the Navigator (navigator.h):
// - The worker owns one thread at a time and shares with it only a small channel with its own
//   mutex; the thread never takes the navigator's state lock, so a selector may call back into
//   the navigator (the C plug-in reads LastDecision) while it runs.
// - Every other method is called with the navigator's state lock held (it serialises them).
// - Watchdog: a selection still running selection.timeout s of navigator time after it was
//   handed over is abandoned: its thread is detached and left to finish, the late answer is
//   discarded (counted in late_answers), and a fresh thread serves the next decision. An
//   abandoned thread keeps its channel, selector and input alive through shared_ptr and
//   touches nothing else, so it may outlive the navigator.
// - Answers are validated (size, finite, non-negative, summing to 1) and sampled here; a
//   failed, invalid or timed-out selection is decided by selection.fallback on the same input.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/policy/selector.h"
#include "intentnav/runtime/latency_stats.h"

namespace intentnav::runtime {

// Selector health since construction (Reset() keeps it, like Latency()).
struct SelectorStats {
  uint64_t requests = 0;   // selections handed to the worker
  uint64_t answered = 0;   // valid answers applied
  uint64_t errors = 0;     // the selector returned an error status or threw
  uint64_t invalid = 0;    // wrong size, non-finite, negative or not summing to 1
  uint64_t timeouts = 0;   // abandoned after selection.timeout
  uint64_t fallbacks = 0;  // decisions made by selection.fallback
  uint64_t stale = 0;      // answers for an older decision or episode (discarded)
  // Answers of abandoned (timed-out) selectors that arrived later (discarded).
  uint64_t late_answers = 0;
  // Abandoned worker threads still blocked in a selector (they exit when it returns).
  uint64_t hung_workers = 0;
};

// The decision the navigator is waiting for: an answer for any other is stale.
struct PendingDecision {
  uint64_t epoch = 0;  // the navigator's episode (bumped by SetGoal / Reset)
  bool exists = false;
  uint64_t id = 0;
  std::size_t candidates = 0;
};

// What Resolve made of a finished (or abandoned) selection.
struct SelectionOutcome {
  bool decided = false;  // `chosen` holds the decision
  int chosen = -1;
  std::vector<double> probabilities;
  std::string selector;  // who decided: the selector asked, or the fallback
  bool by_fallback = false;
  // The asked selector's failure (the decision record keeps it), empty when it answered.
  bool failed = false;
  std::string failure;
};

class SelectionWorker {
 public:
  // `fallback`: selection.fallback, or null for none.
  SelectionWorker(double timeout, uint32_t seed, std::shared_ptr<policy::Selector> fallback);
  ~SelectionWorker();  // Shutdown()
  SelectionWorker(const SelectionWorker&) = delete;
  SelectionWorker& operator=(const SelectionWorker&) = delete;

  // Starts the thread unless one runs (kInternal when the system refuses a thread).
  Status EnsureStarted();
  // Hands `input` to the thread for `selector`; the input is kept for the fallback. After
  // EnsureStarted (kInternal otherwise, nothing changed).
  Status Submit(uint64_t id, uint64_t epoch, double now, std::shared_ptr<policy::Selector> selector,
                std::shared_ptr<const policy::SelectorInput> input);
  // Collects a finished selection or, past the timeout of navigator time, abandons the
  // running one; `out->decided` when that settles `pending`. Returns the selector's failure
  // (kSelectorFailed / kTimeout) when no fallback decided; stale answers are dropped.
  Status Resolve(double now, const PendingDecision& pending, SelectionOutcome* out,
                 LatencyStats* latency);
  // Drops a queued selection and any unapplied answer (SetGoal, Reset); a running one is
  // left to finish and discarded as stale.
  void Drop();
  // Reseeds the sampling of answers (Reset: a new episode samples as the first did).
  void Reseed(uint32_t seed) { rng_.seed(seed); }
  // Stops the thread: waits at most `timeout` s of wall time for a running selector (0: as
  // long as it takes), then detaches it. Called without the navigator's lock.
  void Shutdown();

  bool in_flight() const { return in_flight_; }
  SelectorStats stats() const;

  // Waits for the selection in flight without the navigator's lock (WaitForDecision).
  class Waiter {
   public:
    // kTimeout when the selector is still running after `timeout` s.
    Status Wait(double timeout) const;
    struct Channel;  // defined in selection_worker.cpp

   private:
    friend class SelectionWorker;
    std::shared_ptr<Channel> channel_;
  };
  // A waiter on the selection in flight (one that returns at once when none is).
  Waiter waiter() const;

 private:
  using Channel = Waiter::Channel;
  struct Counters;
  void Abandon();
  Status Fallback(const Status& failure, SelectionOutcome* out);

  double timeout_;
  std::shared_ptr<policy::Selector> fallback_;
  std::mt19937 rng_;
  std::shared_ptr<Channel> channel_;  // null until the thread runs (or after abandon)
  std::thread thread_;
  std::shared_ptr<Counters> counters_;
  // The selection in flight (queued or running): its decision, episode, hand-over time and
  // selector; the input of the latest one is kept for the fallback.
  bool in_flight_ = false;
  uint64_t flight_id_ = 0, flight_epoch_ = 0;
  double flight_stamp_ = 0.0;
  std::string flight_selector_;
  std::shared_ptr<const policy::SelectorInput> last_input_;
  SelectorStats stats_;
};

}  // namespace intentnav::runtime
