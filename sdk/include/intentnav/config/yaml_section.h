// Strict YAML sections for every typed-options loader in the SDK and its adapters: each
// key read is remembered, and Finish() fails on the first key nobody read, so a typo in a
// configuration file is an error that names the key instead of a silently ignored setting.
#pragma once

#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "intentnav/core/status.h"

namespace intentnav::config {

// A YAML mapping whose every key must be consumed; Finish() reports the first that was not.
class Section {
 public:
  Section(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

  Status Check() const {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      return Status(StatusCode::kConfigInvalidValue, Name() + ": expected a mapping");
    }
    return Status::Ok();
  }

  template <typename T>
  Status Get(const char* key, T* value) {
    seen_.insert(key);
    if (!node_ || node_.IsNull()) return Status::Ok();
    const YAML::Node child = node_[key];
    if (!child) return Status::Ok();
    if (!child.IsScalar()) {
      return Status(StatusCode::kConfigInvalidValue, Key(key) + ": expected a scalar");
    }
    try {
      *value = child.as<T>();
    } catch (const YAML::Exception&) {
      return Status(StatusCode::kConfigInvalidValue,
                    Key(key) + ": '" + child.Scalar() + "' is not a valid " + TypeName<T>());
    }
    return Status::Ok();
  }

  // A sequence of strings, e.g. [chair, bed].
  Status GetStrings(const char* key, std::vector<std::string>* value) {
    seen_.insert(key);
    if (!node_ || node_.IsNull()) return Status::Ok();
    const YAML::Node child = node_[key];
    if (!child) return Status::Ok();
    return ReadStrings(child, Key(key), value);
  }

  // A mapping of string -> T (T a scalar or a sequence of strings).
  template <typename T>
  Status GetMap(const char* key, std::map<std::string, T>* value) {
    seen_.insert(key);
    if (!node_ || node_.IsNull()) return Status::Ok();
    const YAML::Node child = node_[key];
    if (!child) return Status::Ok();
    if (!child.IsMap())
      return Status(StatusCode::kConfigInvalidValue, Key(key) + ": expected a mapping");
    std::map<std::string, T> out;
    for (const auto& kv : child) {
      const std::string k = kv.first.Scalar();
      const std::string name = Key(key) + "." + k;
      if constexpr (std::is_same_v<T, std::vector<std::string>>) {
        INTENTNAV_RETURN_IF_ERROR(ReadStrings(kv.second, name, &out[k]));
      } else {
        if (!kv.second.IsScalar())
          return Status(StatusCode::kConfigInvalidValue, name + ": expected a scalar");
        try {
          out[k] = kv.second.as<T>();
        } catch (const YAML::Exception&) {
          return Status(StatusCode::kConfigInvalidValue,
                        name + ": '" + kv.second.Scalar() + "' is not a valid " + TypeName<T>());
        }
      }
    }
    *value = std::move(out);
    return Status::Ok();
  }

  Section Sub(const char* key) {
    seen_.insert(key);
    YAML::Node child;
    if (node_ && node_.IsMap()) child = node_[key];
    return Section(child, Key(key));
  }

  Status Finish() const {
    if (!node_ || !node_.IsMap()) return Status::Ok();
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (seen_.count(k) == 0) {
        return Status(StatusCode::kConfigUnknownKey, "unknown configuration key '" + Key(k) + "'");
      }
    }
    return Status::Ok();
  }

 private:
  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>) return "boolean";
    if constexpr (std::is_integral_v<T>) return "integer";
    if constexpr (std::is_floating_point_v<T>) return "number";
    return "string";
  }
  static Status ReadStrings(const YAML::Node& n, const std::string& name,
                            std::vector<std::string>* value) {
    if (!n.IsSequence())
      return Status(StatusCode::kConfigInvalidValue, name + ": expected a list of strings");
    std::vector<std::string> out;
    for (const auto& item : n) {
      if (!item.IsScalar() || item.Scalar().empty())
        return Status(StatusCode::kConfigInvalidValue, name + ": expected non-empty strings");
      out.push_back(item.Scalar());
    }
    *value = std::move(out);
    return Status::Ok();
  }
  std::string Name() const { return path_.empty() ? "<root>" : path_; }
  std::string Key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> seen_;
};

}  // namespace intentnav::config
