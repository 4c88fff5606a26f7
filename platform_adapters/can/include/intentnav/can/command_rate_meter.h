// The command rate a BaseController achieved on the caller's clock: from the first command
// sent while moving was allowed (stop NONE) to the newest one, so a run's start-up and the
// part of a period after the last command do not bias it. Feed it after every Tick().
#pragma once

#include <cstdint>

#include "intentnav/can/base_controller.h"

namespace intentnav::can {

class CommandRateMeter {
 public:
  void Observe(const BaseControllerStatus& status, double now) {
    if (first_ < 0.0) {
      if (status.stop != SafetyStop::kNone) return;
      first_ = last_ = now;
      first_count_ = last_count_ = status.commands_sent;
      return;
    }
    if (status.commands_sent != last_count_) {
      last_ = now;
      last_count_ = status.commands_sent;
    }
  }
  // Commands per second between the first and the newest observed command; 0 before two.
  double rate() const {
    return last_ > first_ ? static_cast<double>(last_count_ - first_count_) / (last_ - first_)
                          : 0.0;
  }
  uint64_t commands() const { return last_count_ - first_count_; }
  double seconds() const { return last_ > first_ ? last_ - first_ : 0.0; }

 private:
  double first_ = -1.0, last_ = -1.0;
  uint64_t first_count_ = 0, last_count_ = 0;
};

}  // namespace intentnav::can
