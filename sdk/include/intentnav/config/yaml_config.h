// Strict YAML -> NavigatorOptions. Unknown keys, wrong types and out-of-range values are
// errors naming the full key ("frontier.min_cells"). Absent keys keep the paper defaults.
#pragma once

#include <string>

#include "intentnav/core/status.h"
#include "intentnav/runtime/navigator_options.h"

namespace intentnav::config {

Status ParseNavigatorOptions(const std::string& yaml_text, runtime::NavigatorOptions* out);
Status LoadNavigatorOptionsFile(const std::string& path, runtime::NavigatorOptions* out);

// Range and consistency checks shared by the YAML path and C++ callers.
Status ValidateNavigatorOptions(const runtime::NavigatorOptions& options);

}  // namespace intentnav::config
