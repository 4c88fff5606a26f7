// The circuit breaker's states on a hand-driven clock.
#include <gtest/gtest.h>

#include "intentnav/vlm/circuit_breaker.h"

namespace intentnav::vlm {
namespace {

using std::chrono::milliseconds;

TEST(CircuitBreaker, OpensAfterConsecutiveFailuresAndHalfOpensAfterTheCooldown) {
  CircuitBreaker b(3, milliseconds(1000));
  const CircuitBreaker::Clock::time_point t0{};
  b.RecordFailure(t0);
  b.RecordFailure(t0);
  EXPECT_TRUE(b.Allow(t0));  // two failures: still closed
  b.RecordSuccess();         // a success resets the count
  b.RecordFailure(t0);
  b.RecordFailure(t0);
  EXPECT_TRUE(b.Allow(t0));
  b.RecordFailure(t0);  // the third in a row
  EXPECT_TRUE(b.open(t0));
  EXPECT_FALSE(b.Allow(t0 + milliseconds(999)));
  EXPECT_TRUE(b.Allow(t0 + milliseconds(1000)));   // half open: one decision tries
  EXPECT_FALSE(b.Allow(t0 + milliseconds(1001)));  // the others wait while it runs
  b.RecordFailure(t0 + milliseconds(1500));        // it failed: another cooldown
  EXPECT_FALSE(b.Allow(t0 + milliseconds(2499)));
  EXPECT_TRUE(b.Allow(t0 + milliseconds(2500)));
  b.RecordSuccess();  // it succeeded: closed
  EXPECT_FALSE(b.open(t0 + milliseconds(2500)));
  EXPECT_TRUE(b.Allow(t0 + milliseconds(2500)));
}

}  // namespace
}  // namespace intentnav::vlm
