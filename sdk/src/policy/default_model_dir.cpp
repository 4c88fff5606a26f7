// The shipped model's directory. Compiled into the core (the simulator asks whether a model
// is installed) and into the learned module (its default when selection.model is empty).
#include <dlfcn.h>
#include <limits.h>
#include <sys/stat.h>

#include <cstdlib>
#include <string>

#include "intentnav/policy/selector.h"

namespace intentnav::policy {
namespace {

bool IsDir(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// <prefix>/share/intentnav/models/intentnav_selector of the install holding this binary:
// a package or a copied install need not live where it was configured (the core sits in
// <prefix>/lib, the module in <prefix>/lib/intentnav/modules). Empty when none is there.
std::string ModelDirBesideThisBinary() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&ModelDirBesideThisBinary), &info) == 0 ||
      info.dli_fname == nullptr) {
    return std::string();
  }
  char resolved[PATH_MAX];
  if (::realpath(info.dli_fname, resolved) == nullptr) return std::string();
  std::string dir(resolved);
  for (int up = 0; up < 4; ++up) {
    const std::size_t slash = dir.rfind('/');
    if (slash == std::string::npos || slash == 0) break;
    dir.resize(slash);
    const std::string candidate = dir + "/share/intentnav/models/intentnav_selector";
    if (IsDir(candidate)) return candidate;
  }
  return std::string();
}

}  // namespace

std::string DefaultModelDir() {
  const char* env = std::getenv("INTENTNAV_MODEL_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  if (IsDir(INTENTNAV_INSTALLED_MODEL_DIR)) return INTENTNAV_INSTALLED_MODEL_DIR;
  if (std::string beside = ModelDirBesideThisBinary(); !beside.empty()) return beside;
  return INTENTNAV_SOURCE_MODEL_DIR;
}

}  // namespace intentnav::policy
