#include "intentnav/can/base_driver.h"

namespace intentnav::can {

const char* DriverStateName(DriverState state) {
  switch (state) {
    case DriverState::kDisconnected:
      return "DISCONNECTED";
    case DriverState::kEnabling:
      return "ENABLING";
    case DriverState::kReady:
      return "READY";
    case DriverState::kFault:
      return "FAULT";
    case DriverState::kOverridden:
      return "OVERRIDDEN";
    case DriverState::kEstop:
      return "ESTOP";
  }
  return "UNKNOWN";
}

}  // namespace intentnav::can
