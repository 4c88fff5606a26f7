// Strict YAML sections for every typed-options loader in the SDK and its adapters: each
// key read is remembered, and Finish() fails on the first key nobody read, so a typo in a
// configuration file is an error that names the key instead of a silently ignored setting.
// Strict also means: one document, no duplicate keys, numbers and booleans unquoted, and
// booleans spelled true / false (YAML 1.1's yes / on / True are refused, as 1 is).
// Messages quote key names only (escaped, truncated), never a value or other file content.
#pragma once

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "intentnav/config/echo.h"
#include "intentnav/core/status.h"

namespace intentnav::config {

// A key as an error message may quote it: a name of letters, digits, '_' and '-' (at most
// kMaxEchoBytes) in quotes; anything else is described, not quoted (a line of a file that is
// not a configuration, such as /etc/shadow, must not reach a log).
inline std::string QuotedKey(const std::string& key) {
  bool name = !key.empty() && key.size() <= kMaxEchoBytes;
  for (char c : key) {
    name = name && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.');
  }
  if (name) return "'" + key + "'";
  return "<a " + std::to_string(key.size()) + "-byte key that is not a configuration name>";
}

// Counts documents without building them. yaml-cpp 0.7 (Debian 12) has no limit of its own:
// its LoadAll loops forever, allocating, on a stray flow token such as "," (upstream
// jbeder/yaml-cpp#1040, fixed by PR 1319 in 0.8), so documents are counted through the
// parser's event interface and counting stops at two.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Parses exactly one YAML document: more than one is kConfigParse (a second document would
// be silently ignored otherwise).
inline Status LoadSingleDocument(const std::string& yaml_text, YAML::Node* root) {
  try {
    std::istringstream stream(yaml_text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    int documents = 0;
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
    if (documents > 1) {
      return Status(StatusCode::kConfigParse,
                    "configuration text is not one YAML document: it holds 2 or more documents, "
                    "or a stray ',' outside a flow collection");
    }
    *root = documents == 0 ? YAML::Node() : YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's messages name a line and column, but escape them anyway.
    return Status(StatusCode::kConfigParse, "YAML parse error: " + Printable(e.what(), 160));
  }
  return Status::Ok();
}

// A YAML mapping whose every key must be consumed; Finish() reports the first that was not.
class Section {
 public:
  Section(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

  // A mapping (or absent) with scalar, unique keys.
  Status Check() const {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      return Status(StatusCode::kConfigInvalidValue, Name() + ": expected a mapping");
    }
    return CheckKeys(node_, path_);
  }

  template <typename T>
  Status Get(const char* key, T* value) {
    seen_.insert(key);
    if (!node_ || node_.IsNull()) return Status::Ok();
    const YAML::Node child = node_[key];
    if (!child) return Status::Ok();
    return ReadScalar(child, Key(key), value);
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
    INTENTNAV_RETURN_IF_ERROR(CheckKeys(child, Key(key)));
    std::map<std::string, T> out;
    for (const auto& kv : child) {
      const std::string k = kv.first.Scalar();
      const std::string name = Key(key) + "." + k;
      if constexpr (std::is_same_v<T, std::vector<std::string>>) {
        INTENTNAV_RETURN_IF_ERROR(ReadStrings(kv.second, name, &out[k]));
      } else {
        INTENTNAV_RETURN_IF_ERROR(ReadScalar(kv.second, name, &out[k]));
      }
    }
    *value = std::move(out);
    return Status::Ok();
  }

  // Whether the mapping holds `key` (does not count as reading it).
  bool Has(const char* key) const { return node_ && node_.IsMap() && node_[key]; }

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
        return Status(StatusCode::kConfigUnknownKey,
                      "unknown configuration key " + QuotedKey(Key(k)));
      }
    }
    return Status::Ok();
  }

 private:
  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>) return "a boolean (true or false)";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    return "a string";
  }

  // One scalar of type T. Numbers and booleans must be plain (unquoted) scalars, booleans
  // exactly true / false, unsigned integers non-negative; the value is never quoted back.
  template <typename T>
  static Status ReadScalar(const YAML::Node& n, const std::string& name, T* value) {
    if (!n.IsScalar()) {
      return Status(StatusCode::kConfigInvalidValue, QuotedKey(name) + ": expected a scalar");
    }
    const std::string bad = QuotedKey(name) + ": expected " + TypeName<T>();
    if constexpr (!std::is_same_v<T, std::string>) {
      // yaml-cpp tags a quoted scalar "!" and a plain one "?": '8' is a string, not 8.
      if (n.Tag() == "!") return Status(StatusCode::kConfigInvalidValue, bad + ", not a string");
    }
    if constexpr (std::is_same_v<T, bool>) {
      if (n.Scalar() != "true" && n.Scalar() != "false") {
        return Status(StatusCode::kConfigInvalidValue, bad);
      }
    }
    if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
      // yaml-cpp reads "-1" into an unsigned type by wrapping it.
      if (!n.Scalar().empty() && n.Scalar()[0] == '-') {
        return Status(StatusCode::kConfigInvalidValue, bad + " >= 0");
      }
    }
    try {
      *value = n.as<T>();
    } catch (const YAML::Exception&) {
      return Status(StatusCode::kConfigInvalidValue, bad);
    }
    return Status::Ok();
  }

  // Every key of a mapping is a scalar and appears once (yaml-cpp keeps duplicates, and
  // node[key] silently returns the first).
  static Status CheckKeys(const YAML::Node& map, const std::string& path) {
    if (!map || !map.IsMap()) return Status::Ok();
    std::set<std::string> keys;
    for (const auto& kv : map) {
      const std::string where = path.empty() ? std::string("<root>") : QuotedKey(path);
      if (!kv.first.IsScalar()) {
        return Status(StatusCode::kConfigInvalidValue, where + ": a key is not a scalar");
      }
      const std::string k = kv.first.Scalar();
      if (!keys.insert(k).second) {
        return Status(
            StatusCode::kConfigInvalidValue,
            "duplicate configuration key " + QuotedKey(path.empty() ? k : path + "." + k));
      }
    }
    return Status::Ok();
  }

  static Status ReadStrings(const YAML::Node& n, const std::string& name,
                            std::vector<std::string>* value) {
    if (!n.IsSequence())
      return Status(StatusCode::kConfigInvalidValue,
                    QuotedKey(name) + ": expected a list of strings");
    std::vector<std::string> out;
    for (const auto& item : n) {
      if (!item.IsScalar() || item.Scalar().empty())
        return Status(StatusCode::kConfigInvalidValue,
                      QuotedKey(name) + ": expected non-empty strings");
      out.push_back(item.Scalar());
    }
    *value = std::move(out);
    return Status::Ok();
  }
  std::string Name() const { return path_.empty() ? "<root>" : QuotedKey(path_); }
  std::string Key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> seen_;
};

}  // namespace intentnav::config
