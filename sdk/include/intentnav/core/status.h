// Status: the error vocabulary of the core. Values are pinned and equal to the C API's
// intentnav_status so the exception firewall converts without a table.
#pragma once

#include <string>
#include <utility>

namespace intentnav {

enum class StatusCode : int {
  kOk = 0,
  kNullArgument = 1,
  kInvalidArgument = 2,
  kNonFinite = 3,
  kBufferTooSmall = 4,
  kSizeMismatch = 5,
  kUnsupportedEncoding = 6,
  kTimeBackwards = 7,
  kPoseUnavailable = 8,
  kConfigParse = 9,
  kConfigUnknownKey = 10,
  kConfigInvalidValue = 11,
  kVersionMismatch = 12,
  kStructSize = 13,
  kIo = 14,
  kOutOfMemory = 15,
  kInternal = 16,
  kIndexOutOfRange = 17,
  kNotReady = 18,
  kUnknownCategory = 19,  // a goal or label the configuration does not know
  kTimeout = 20,
  kSelectorFailed = 21,      // a selector returned an error or an invalid distribution
  kTimeJump = 22,            // a stamp too far ahead of the latest accepted one of its stream
  kConfigFileRejected = 23,  // a configuration path that is not a regular file of bounded size
  kModuleNotFound = 24,      // a selector module that is not installed or does not load
  kModuleVersion = 25,       // a selector module of another ABI version
};

// Stable, upper-case name of a code ("INVALID_ARGUMENT").
const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

#define INTENTNAV_RETURN_IF_ERROR(expr)   \
  do {                                    \
    ::intentnav::Status _status = (expr); \
    if (!_status.ok()) return _status;    \
  } while (0)

}  // namespace intentnav
