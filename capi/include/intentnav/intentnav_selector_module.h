/*
 * IntentNav SDK — selector modules (C99).
 *
 * A selector module is a shared library that the navigator loads with dlopen the first time
 * a configuration (`selection.selector: NAME`) or intentnav_navigator_load_selector asks for
 * a selector that is not a built-in baseline. The learned selector ships this way
 * (libintentnav-learned.so.1, Debian package intentnav-learned), so a program that never
 * asks for it never maps libtorch. Third parties write modules against this header alone.
 *
 * Naming and search. Selector NAME ([a-z][a-z0-9_]*, at most 32 characters) is the file
 * libintentnav-NAME.so.MAJOR (MAJOR = INTENTNAV_VERSION_MAJOR), searched in order in
 *   1. each directory of $INTENTNAV_MODULE_PATH (colon-separated),
 *   2. <directory of libintentnav.so>/intentnav/modules, then that directory itself, then
 *      <that directory>/../lib/intentnav/modules (for a program linking libintentnav.a, the
 *      program's directory takes the library's place),
 *   3. the configured install's module directory (<libdir>/intentnav/modules).
 * A module stays loaded until the process exits (runtimes such as libtorch do not unload).
 *
 * Contract. The module exports one function, INTENTNAV_SELECTOR_MODULE_ENTRY, returning a
 * table of functions with static storage. The host checks abi_version and struct_size
 * before using anything else: a module of another ABI is refused with
 * INTENTNAV_ERROR_MODULE_VERSION, a file that is missing or fails to load with
 * INTENTNAV_ERROR_MODULE_NOT_FOUND. Nothing of the module's C++ runtime (exceptions,
 * allocations) may cross the table: every function returns a status and writes a message.
 *
 * Threads. create and destroy run on the thread creating or destroying the navigator;
 * select runs on the navigator's worker thread, needs_image on the thread calling
 * intentnav_navigator_update, possibly while select runs: a module that caches must lock.
 * One instance serves one navigator; a module may be asked for several instances.
 */
#ifndef INTENTNAV_INTENTNAV_SELECTOR_MODULE_H
#define INTENTNAV_INTENTNAV_SELECTOR_MODULE_H

#include <stddef.h>
#include <stdint.h>

#include "intentnav/intentnav.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Bumped when the table or the structs below change incompatibly. */
#define INTENTNAV_SELECTOR_MODULE_ABI_VERSION 1u
/** The one symbol a module exports (type intentnav_selector_module_entry_fn). */
#define INTENTNAV_SELECTOR_MODULE_ENTRY "intentnav_selector_module_entry"

/** What a module instance is created with. Strings are NUL-terminated and valid only
 *  during create. */
typedef struct intentnav_selector_module_config {
  uint32_t struct_size;  /**< sizeof(intentnav_selector_module_config) of the host */
  const char* name;      /**< the selector name asked for ("learned") */
  const char* model_dir; /**< selection.model; "" when not configured (module's default) */
  uint32_t seed;         /**< selection.seed, for modules that draw */
  /** The configuration's top-level section named after this module (`vlm:` for
   *  `selection.selector: vlm`) as YAML text, "" when absent; the module checks its keys
   *  and answers CONFIG_UNKNOWN_KEY / CONFIG_INVALID_VALUE naming them. */
  const char* options_yaml;
} intentnav_selector_module_config;

/** Where the latest select of an instance spent its time (s; 0: the stage does not apply),
 *  for modules that talk to a server: encoding the request, the exchange with the server
 *  (network and the server's own work) and reading the answer. */
typedef struct intentnav_selector_module_timing {
  uint32_t struct_size; /**< sizeof(intentnav_selector_module_timing) of the host */
  double encode_s;      /**< building the request (images included) */
  double transport_s;   /**< network and server */
  double parse_s;       /**< reading and checking the answer */
} intentnav_selector_module_timing;

/** The table a module returns. Every function pointer up to select is required; later
 *  members are optional (NULL, or beyond the module's struct_size: a module built against
 *  an older header of the same ABI). */
typedef struct intentnav_selector_module {
  uint32_t struct_size; /**< sizeof(intentnav_selector_module) of the module */
  uint32_t abi_version; /**< INTENTNAV_SELECTOR_MODULE_ABI_VERSION of the module */
  const char* name;     /**< the selector's name, as in selection.selector */
  const char* version;  /**< the module's own version string */
  /** Creates an instance (loads models, connects...).
   *  \param[out] instance opaque, passed to the other functions.
   *  \param[out] message  on failure a short reason, NUL-terminated, at most
   *                       message_capacity bytes (never file contents).
   *  \return INTENTNAV_OK or a specific status (IO for a missing model file,
   *          CONFIG_INVALID_VALUE for a malformed one, ...). */
  intentnav_status (*create)(const intentnav_selector_module_config* config, void** instance,
                             char* message, size_t message_capacity);
  void (*destroy)(void* instance);
  /** Non-zero when select wants the candidates' memory images (request->images). */
  int32_t (*wants_images)(void* instance);
  /** Non-zero when the memory image of frame `image_id` (request->image_ids) must be
   *  decoded for the next request; a module that caches per-frame work answers 0 for
   *  frames it has seen, and the host then passes no pixels for them. */
  int32_t (*needs_image)(void* instance, uint64_t image_id);
  /** As intentnav_select_fn: one probability per candidate, finite, >= 0, summing to 1.
   *  \param[out] message on failure, as in create. */
  intentnav_status (*select)(void* instance, const intentnav_selector_request* request,
                             double* probabilities, char* message, size_t message_capacity);
  /** Optional: the stages of this instance's latest successful select, called on the
   *  worker thread right after it. Returns 0 (nothing reported) or 1 (timing filled); the
   *  host adds them to the latency report (INTENTNAV_LATENCY_SELECTOR_ENCODE...). */
  int32_t (*last_timing)(void* instance, intentnav_selector_module_timing* timing);
} intentnav_selector_module;

/** The exported entry point.
 *  \param host_abi_version INTENTNAV_SELECTOR_MODULE_ABI_VERSION of the host.
 *  \return the module's table (static storage); NULL when the module cannot serve this
 *          host's ABI. */
typedef const intentnav_selector_module* (*intentnav_selector_module_entry_fn)(
    uint32_t host_abi_version);

#ifdef __cplusplus
}
#endif

#endif /* INTENTNAV_INTENTNAV_SELECTOR_MODULE_H */
