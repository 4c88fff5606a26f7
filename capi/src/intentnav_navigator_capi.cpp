// The C API of the navigator's lifecycle: creation from YAML text or a configuration file
// (both checked against the caller's API version first) and destruction.
#include <memory>

#include "capi_internal.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

intentnav_status CreateFromOptions(const intentnav::runtime::NavigatorOptions& options,
                                   intentnav_navigator** out) {
  auto handle = std::make_unique<intentnav_navigator>();
  const Status s = intentnav::runtime::Navigator::Create(options, &handle->nav);
  if (!s.ok()) return Record(nullptr, s);
  *out = handle.release();
  return INTENTNAV_OK;
}

}  // namespace

extern "C" {

intentnav_status intentnav_navigator_create(const char* yaml_text, uint32_t api_version,
                                            intentnav_navigator** out) {
  INTENTNAV_CAPI_BEGIN
  if (out == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "out is NULL");
  *out = nullptr;
  INTENTNAV_RECORD_IF_ERROR(nullptr, CheckVersion(api_version));
  intentnav::runtime::NavigatorOptions options;
  if (yaml_text != nullptr) {
    INTENTNAV_RECORD_IF_ERROR(nullptr,
                              intentnav::config::ParseNavigatorOptions(yaml_text, &options));
  }
  return CreateFromOptions(options, out);
  INTENTNAV_CAPI_END(nullptr)
}

intentnav_status intentnav_navigator_create_from_file(const char* path, uint32_t api_version,
                                                      intentnav_navigator** out) {
  INTENTNAV_CAPI_BEGIN
  if (out == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "out is NULL");
  *out = nullptr;
  if (path == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "path is NULL");
  INTENTNAV_RECORD_IF_ERROR(nullptr, CheckVersion(api_version));
  intentnav::runtime::NavigatorOptions options;
  INTENTNAV_RECORD_IF_ERROR(nullptr, intentnav::config::LoadNavigatorOptionsFile(path, &options));
  return CreateFromOptions(options, out);
  INTENTNAV_CAPI_END(nullptr)
}

void intentnav_navigator_destroy(intentnav_navigator* navigator) {
  try {
    delete navigator;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

}  // extern "C"
