#include "intentnav/policy/selector_module.h"

#include <dlfcn.h>
#include <limits.h>
#include <sys/stat.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>

#include "intentnav/config/echo.h"
#include "intentnav/intentnav_selector_module.h"
#include "intentnav/policy/selector_request.h"

namespace intentnav::policy {
namespace {

constexpr std::size_t kMaxNameLength = 32;
constexpr std::size_t kModuleMessageBytes = 256;

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string DirectoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

// The directory of the binary this code is linked into: libintentnav.so, or the program
// itself when the static library is linked in. Empty when unknown.
std::string CoreDirectory() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&CoreDirectory), &info) == 0 || info.dli_fname == nullptr)
    return std::string();
  char resolved[PATH_MAX];
  if (::realpath(info.dli_fname, resolved) == nullptr) return std::string();
  return DirectoryOf(resolved);
}

StatusCode FromC(intentnav_status st) {
  const int v = static_cast<int>(st);
  if (v <= 0 || v > static_cast<int>(StatusCode::kModuleVersion)) return StatusCode::kInternal;
  return static_cast<StatusCode>(v);
}

// A module's message: cut and made printable like any echoed text (it may quote paths).
std::string ModuleMessage(const char* buffer) {
  return config::Printable(std::string(buffer, ::strnlen(buffer, kModuleMessageBytes)), 200);
}

// A loaded module's table. Modules are never unloaded (libtorch does not support it, and an
// abandoned selector thread may still be running in one).
std::mutex g_modules_mutex;
std::map<std::string, const intentnav_selector_module*> g_modules;

Status CheckTable(const std::string& name, const std::string& path,
                  const intentnav_selector_module* m) {
  const std::string where = "selector module '" + name + "' (" + config::Printable(path, 160) + ")";
  if (m == nullptr) {
    return Status(StatusCode::kModuleVersion,
                  where + " does not serve module ABI " +
                      std::to_string(INTENTNAV_SELECTOR_MODULE_ABI_VERSION) +
                      ": install a module built for this library");
  }
  if (m->abi_version != INTENTNAV_SELECTOR_MODULE_ABI_VERSION) {
    return Status(StatusCode::kModuleVersion,
                  where + " is built for module ABI " + std::to_string(m->abi_version) +
                      ", this library uses " +
                      std::to_string(INTENTNAV_SELECTOR_MODULE_ABI_VERSION));
  }
  // Up to select everything is required; last_timing came later in the same ABI.
  if (m->struct_size < offsetof(intentnav_selector_module, last_timing) || m->create == nullptr ||
      m->destroy == nullptr || m->wants_images == nullptr || m->needs_image == nullptr ||
      m->select == nullptr) {
    return Status(StatusCode::kModuleVersion, where + " has an incomplete function table");
  }
  return Status::Ok();
}

std::string NotFoundMessage(const std::string& name, const std::string& detail) {
  std::string msg = "selector module '" + name + "' " + detail;
  const std::string package = SelectorModulePackage(name);
  if (!package.empty()) msg += "; install the Debian package " + package;
  msg += " or set INTENTNAV_MODULE_PATH";
  return msg;
}

Status LoadModule(const std::string& name, const intentnav_selector_module** out) {
  std::lock_guard<std::mutex> lock(g_modules_mutex);
  if (auto it = g_modules.find(name); it != g_modules.end()) {
    *out = it->second;
    return Status::Ok();
  }
  std::string path;
  INTENTNAV_RETURN_IF_ERROR(FindSelectorModule(name, &path));
  // RTLD_LOCAL: the module's own symbols (and its copy of libtorch's users) stay private.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    return Status(
        StatusCode::kModuleNotFound,
        NotFoundMessage(
            name, "did not load (" + config::Printable(why ? why : "dlopen failed", 200) + ")"));
  }
  auto entry = reinterpret_cast<intentnav_selector_module_entry_fn>(
      ::dlsym(handle, INTENTNAV_SELECTOR_MODULE_ENTRY));
  if (entry == nullptr) {
    return Status(StatusCode::kModuleVersion, "selector module '" + name + "' (" +
                                                  config::Printable(path, 160) +
                                                  ") has no " INTENTNAV_SELECTOR_MODULE_ENTRY
                                                  ": not an IntentNav selector module");
  }
  const intentnav_selector_module* table = entry(INTENTNAV_SELECTOR_MODULE_ABI_VERSION);
  INTENTNAV_RETURN_IF_ERROR(CheckTable(name, path, table));
  g_modules.emplace(name, table);
  *out = table;
  return Status::Ok();
}

// One module instance behind the Selector interface.
class ModuleSelector final : public Selector {
 public:
  ModuleSelector(const intentnav_selector_module* module, void* instance, std::string name)
      : module_(module),
        instance_(instance),
        name_(std::move(name)),
        wants_images_(module->wants_images(instance) != 0),
        has_timing_(module->struct_size >= offsetof(intentnav_selector_module, last_timing) +
                                               sizeof(module->last_timing) &&
                    module->last_timing != nullptr) {}
  ~ModuleSelector() override { module_->destroy(instance_); }
  ModuleSelector(const ModuleSelector&) = delete;
  ModuleSelector& operator=(const ModuleSelector&) = delete;

  const char* name() const override { return name_.c_str(); }
  bool wants_images() const override { return wants_images_; }
  bool NeedsImage(uint64_t image_id) const override {
    return wants_images_ && module_->needs_image(instance_, image_id) != 0;
  }

  Status Select(const SelectorInput& in, std::vector<double>* probabilities) override {
    INTENTNAV_RETURN_IF_ERROR(ValidateSelectorInput(in));
    const SelectorRequest request(in, wants_images_);
    std::vector<double> p(in.candidates.size(), 0.0);
    char message[kModuleMessageBytes] = {0};
    const intentnav_status st =
        module_->select(instance_, &request.request(), p.data(), message, sizeof(message));
    if (st != INTENTNAV_OK) {
      return Status(StatusCode::kSelectorFailed, "selector '" + name_ + "' returned " +
                                                     StatusCodeName(FromC(st)) + ": " +
                                                     ModuleMessage(message));
    }
    // The navigator checks the distribution like any selector's (counted as invalid).
    *probabilities = std::move(p);
    return Status::Ok();
  }

  bool LastTiming(SelectorTiming* timing) const override {
    if (!has_timing_) return false;
    intentnav_selector_module_timing t{};
    t.struct_size = sizeof t;
    if (module_->last_timing(instance_, &t) != 1) return false;
    for (double v : {t.encode_s, t.transport_s, t.parse_s})
      if (!std::isfinite(v) || v < 0.0 || v > 3600.0) return false;  // a module's garbage
    *timing = SelectorTiming{t.encode_s, t.transport_s, t.parse_s};
    return true;
  }

 private:
  const intentnav_selector_module* module_;
  void* instance_;
  std::string name_;
  bool wants_images_;
  bool has_timing_;  // the table has last_timing (a later member of ABI 1)
};

}  // namespace

bool IsBuiltinSelector(const std::string& name) {
  return name == "random" || name == "nearest" || name == "heading";
}

bool IsSelectorModuleName(const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength || name[0] < 'a' || name[0] > 'z') return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

std::string SelectorModuleFileName(const std::string& name) {
  return "libintentnav-" + name + ".so." + std::to_string(INTENTNAV_VERSION_MAJOR);
}

std::vector<std::string> SelectorModuleSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("INTENTNAV_MODULE_PATH"); env != nullptr) {
    std::string list(env);
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t colon = list.find(':', start);
      const std::string dir =
          list.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      if (!dir.empty()) dirs.push_back(dir);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  if (const std::string core = CoreDirectory(); !core.empty()) {
    dirs.push_back(core + "/intentnav/modules");
    dirs.push_back(core);
    // A program linking the static library from <prefix>/bin (intentnav-sim); in the build
    // tree, where modules are built into lib/intentnav/modules, every binary one level down.
    dirs.push_back(core + "/../lib/intentnav/modules");
  }
  dirs.push_back(INTENTNAV_INSTALLED_MODULE_DIR);
  return dirs;
}

std::string SelectorModulePackage(const std::string& name) {
  if (name == "learned") return "intentnav-learned";
  return std::string();
}

Status FindSelectorModule(const std::string& name, std::string* path) {
  if (!IsSelectorModuleName(name)) {
    return Status(StatusCode::kInvalidArgument,
                  "selector name '" + config::Echo(name) +
                      "' is not a baseline (random, nearest, heading) nor a module name "
                      "([a-z][a-z0-9_]*, at most 32 characters)");
  }
  const std::string file = SelectorModuleFileName(name);
  std::string searched;
  for (const std::string& dir : SelectorModuleSearchPath()) {
    if (IsFile(dir + "/" + file)) {
      if (path != nullptr) *path = dir + "/" + file;
      return Status::Ok();
    }
    searched += (searched.empty() ? "" : ":") + dir;
  }
  return Status(
      StatusCode::kModuleNotFound,
      NotFoundMessage(name, "not found: no " + file + " in " + config::Printable(searched, 200)));
}

Status MakeModuleSelector(const std::string& name, const std::string& model_dir, uint32_t seed,
                          const std::string& options_yaml, std::unique_ptr<Selector>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "selector output is NULL");
  const intentnav_selector_module* module = nullptr;
  INTENTNAV_RETURN_IF_ERROR(LoadModule(name, &module));
  intentnav_selector_module_config config{};
  config.struct_size = sizeof(config);
  config.name = name.c_str();
  config.model_dir = model_dir.c_str();
  config.seed = seed;
  config.options_yaml = options_yaml.c_str();
  void* instance = nullptr;
  char message[kModuleMessageBytes] = {0};
  const intentnav_status st = module->create(&config, &instance, message, sizeof(message));
  if (st != INTENTNAV_OK) {
    return Status(FromC(st), "selector module '" + name + "': " + ModuleMessage(message));
  }
  if (instance == nullptr) {
    return Status(StatusCode::kInternal,
                  "selector module '" + name + "' created no instance and reported no error");
  }
  *out = std::make_unique<ModuleSelector>(module, instance, name);
  return Status::Ok();
}

}  // namespace intentnav::policy
