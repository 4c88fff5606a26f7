// Stops calling a server that keeps failing: after `failures` consecutive failed decisions
// the circuit opens and decisions fail at once (the navigator's fallback decides) for
// `cooldown`; then one decision may try again (half open), and its success closes the
// circuit, its failure opens it for another cooldown. Thread-safe; time is passed in.
#pragma once

#include <chrono>
#include <mutex>

namespace intentnav::vlm {

class CircuitBreaker {
 public:
  using Clock = std::chrono::steady_clock;

  CircuitBreaker(int failures, std::chrono::milliseconds cooldown)
      : failures_(failures), cooldown_(cooldown) {}

  // Whether a decision may call the server now.
  bool Allow(Clock::time_point now);
  void RecordSuccess();
  void RecordFailure(Clock::time_point now);
  bool open(Clock::time_point now) const;

 private:
  const int failures_;
  const std::chrono::milliseconds cooldown_;
  mutable std::mutex mutex_;
  int consecutive_ = 0;
  bool tripped_ = false;
  Clock::time_point reopen_at_{};
};

}  // namespace intentnav::vlm
