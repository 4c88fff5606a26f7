#include "intentnav/dds/unitree_api.h"

#include <cctype>

namespace intentnav::dds::unitree {

Status ValidateServiceName(const std::string& service) {
  if (service.empty()) return Status(StatusCode::kInvalidArgument, "service name is empty");
  for (char c : service) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      return Status(StatusCode::kInvalidArgument,
                    "service name '" + service + "' may only hold [A-Za-z0-9_]");
    }
  }
  return Status::Ok();
}

std::string RequestTopic(const std::string& service) { return "rt/api/" + service + "/request"; }
std::string ResponseTopic(const std::string& service) { return "rt/api/" + service + "/response"; }

Status CodeToStatus(int32_t code, const std::string& context) {
  if (code == 0) return Status::Ok();
  const std::string prefix = "unitree error " + std::to_string(code);
  switch (code) {
    case kErrNoMatchedReader:
      return Status(StatusCode::kNotReady, prefix + " (no matched reader): " + context);
    case kErrTimeout:
      return Status(StatusCode::kTimeout, prefix + " (timeout): " + context);
    case kErrBadParameter:
      return Status(StatusCode::kInvalidArgument, prefix + " (bad parameter): " + context);
    case kErrApiNotImplemented:
      return Status(StatusCode::kIo, prefix + " (api not implemented): " + context);
    default:
      return Status(StatusCode::kIo, prefix + ": " + context);
  }
}

}  // namespace intentnav::dds::unitree
