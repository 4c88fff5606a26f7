#include "intentnav/sim/benchmark/module_options.h"

#include <yaml-cpp/yaml.h>

#include "intentnav/config/echo.h"
#include "intentnav/config/yaml_section.h"

namespace intentnav::sim {

Status MergeModuleOptions(const std::string& endpoint, const std::vector<std::string>& settings,
                          std::string* section) {
  if (section == nullptr) return Status(StatusCode::kNullArgument, "section output is NULL");
  if (endpoint.empty() && settings.empty()) return Status::Ok();
  YAML::Node root;
  INTENTNAV_RETURN_IF_ERROR(config::LoadSingleDocument(*section, &root));
  if (root && !root.IsNull() && !root.IsMap())
    return Status(StatusCode::kConfigInvalidValue, "the module's section is not a mapping");
  YAML::Node merged(YAML::NodeType::Map);
  if (root && root.IsMap()) merged = root;
  if (!endpoint.empty()) merged["endpoint"] = endpoint;
  for (const std::string& s : settings) {
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      return Status(StatusCode::kInvalidArgument,
                    "module option " + config::Echo(s) + " is not KEY=VALUE");
    }
    YAML::Node value;
    INTENTNAV_RETURN_IF_ERROR(config::LoadSingleDocument(s.substr(eq + 1), &value));
    if (value && !value.IsScalar() && !value.IsNull()) {
      return Status(StatusCode::kInvalidArgument,
                    "module option " + config::Echo(s.substr(0, eq)) + ": expected a scalar");
    }
    merged[s.substr(0, eq)] = value;
  }
  YAML::Emitter out;
  out << merged;
  *section = out.c_str();
  return Status::Ok();
}

}  // namespace intentnav::sim
