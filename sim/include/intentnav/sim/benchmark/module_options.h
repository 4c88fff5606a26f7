// The benchmark's command-line settings for a selector module's own configuration section
// (`vlm:` for --selector vlm): --endpoint and --module-option KEY=VALUE, merged over the
// section the navigator YAML already has, as YAML text for SelectionOptions::module_options.
#pragma once

#include <string>
#include <vector>

#include "intentnav/core/status.h"

namespace intentnav::sim {

// `section`: the YAML the configuration gave ("" for none), replaced by the merged text.
// `endpoint` ("" for none) sets the key `endpoint`; each KEY=VALUE sets KEY to VALUE read as
// a YAML scalar (so timeout_ms=8000 is a number). kInvalidArgument for a setting without
// '=' or with an empty key; the module itself checks the keys and values.
Status MergeModuleOptions(const std::string& endpoint, const std::vector<std::string>& settings,
                          std::string* section);

}  // namespace intentnav::sim
