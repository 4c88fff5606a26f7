// Selector modules: selectors in their own shared libraries (intentnav_selector_module.h),
// loaded with dlopen the first time a configuration or a C API call names them, so the core
// never links their dependencies (libtorch for the learned selector). GStreamer and OpenCV's
// videoio back-ends load the same way.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/policy/selector.h"

namespace intentnav::policy {

// random, nearest and heading: compiled into the core.
bool IsBuiltinSelector(const std::string& name);
// [a-z][a-z0-9_]*, at most 32 characters: the shape of a module selector's name (checked
// before any file name is built from it).
bool IsSelectorModuleName(const std::string& name);
// libintentnav-NAME.so.MAJOR
std::string SelectorModuleFileName(const std::string& name);
// The directories searched, in order (intentnav_selector_module.h): $INTENTNAV_MODULE_PATH,
// <dir of the core>/intentnav/modules, <dir of the core>, <dir of the core>/../lib/intentnav/
// modules, the configured install's module directory.
std::vector<std::string> SelectorModuleSearchPath();
// The Debian package that provides one of the project's modules ("" for others).
std::string SelectorModulePackage(const std::string& name);

// Loads module `name` once per process (later calls reuse it; it is never unloaded) and
// creates an instance behind the Selector interface. kInvalidArgument: malformed name;
// kModuleNotFound: no file in the search path, or dlopen failed (the message has the reason
// and the package); kModuleVersion: no entry point, or a table of another ABI; else the
// module's own status from create (kIo for a missing model...).
Status MakeModuleSelector(const std::string& name, const std::string& model_dir, uint32_t seed,
                          const std::string& options_yaml, std::unique_ptr<Selector>* out);

// The file of module `name` in the search path, without loading it: kInvalidArgument for a
// malformed name, kModuleNotFound (naming the file and package) when no directory has it.
Status FindSelectorModule(const std::string& name, std::string* path);

}  // namespace intentnav::policy
