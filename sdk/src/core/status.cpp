#include "intentnav/core/status.h"

namespace intentnav {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "OK";
    case StatusCode::kNullArgument:
      return "NULL_ARGUMENT";
    case StatusCode::kInvalidArgument:
      return "INVALID_ARGUMENT";
    case StatusCode::kNonFinite:
      return "NON_FINITE";
    case StatusCode::kBufferTooSmall:
      return "BUFFER_TOO_SMALL";
    case StatusCode::kSizeMismatch:
      return "SIZE_MISMATCH";
    case StatusCode::kUnsupportedEncoding:
      return "UNSUPPORTED_ENCODING";
    case StatusCode::kTimeBackwards:
      return "TIME_BACKWARDS";
    case StatusCode::kPoseUnavailable:
      return "POSE_UNAVAILABLE";
    case StatusCode::kConfigParse:
      return "CONFIG_PARSE";
    case StatusCode::kConfigUnknownKey:
      return "CONFIG_UNKNOWN_KEY";
    case StatusCode::kConfigInvalidValue:
      return "CONFIG_INVALID_VALUE";
    case StatusCode::kVersionMismatch:
      return "VERSION_MISMATCH";
    case StatusCode::kStructSize:
      return "STRUCT_SIZE";
    case StatusCode::kIo:
      return "IO";
    case StatusCode::kOutOfMemory:
      return "OUT_OF_MEMORY";
    case StatusCode::kInternal:
      return "INTERNAL";
    case StatusCode::kIndexOutOfRange:
      return "INDEX_OUT_OF_RANGE";
    case StatusCode::kNotReady:
      return "NOT_READY";
    case StatusCode::kUnknownCategory:
      return "UNKNOWN_CATEGORY";
    case StatusCode::kTimeout:
      return "TIMEOUT";
    case StatusCode::kSelectorFailed:
      return "SELECTOR_FAILED";
    case StatusCode::kTimeJump:
      return "TIME_JUMP";
    case StatusCode::kConfigFileRejected:
      return "CONFIG_FILE_REJECTED";
    case StatusCode::kModuleNotFound:
      return "MODULE_NOT_FOUND";
    case StatusCode::kModuleVersion:
      return "MODULE_VERSION";
  }
  return "UNKNOWN_STATUS";
}

}  // namespace intentnav
