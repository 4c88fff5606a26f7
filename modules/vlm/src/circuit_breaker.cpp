#include "intentnav/vlm/circuit_breaker.h"

namespace intentnav::vlm {

bool CircuitBreaker::Allow(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!tripped_) return true;
  if (now < reopen_at_) return false;
  // Half open: this decision tries; until it reports, others wait another cooldown.
  reopen_at_ = now + cooldown_;
  return true;
}

void CircuitBreaker::RecordSuccess() {
  std::lock_guard<std::mutex> lock(mutex_);
  consecutive_ = 0;
  tripped_ = false;
}

void CircuitBreaker::RecordFailure(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++consecutive_;
  if (tripped_ || consecutive_ >= failures_) {
    tripped_ = true;
    reopen_at_ = now + cooldown_;
  }
}

bool CircuitBreaker::open(Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tripped_ && now < reopen_at_;
}

}  // namespace intentnav::vlm
