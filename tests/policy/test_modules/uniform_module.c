/* A selector module written in C99 against the installed header alone, as a third party
 * would: uniform probabilities over the candidates. Its behaviour is driven by its inputs so
 * the tests can reach every path of the host:
 *   model_dir "fail"   create fails with IO
 *   a "reject" key in its configuration section: create fails with CONFIG_UNKNOWN_KEY
 *   goal "fail"        select fails with SELECTOR_FAILED
 *   goal "invalid"     select answers probabilities that do not sum to 1
 * and needs_image asks for the pixels of odd frame ids only. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "intentnav/intentnav_selector_module.h"

typedef struct uniform_instance {
  uint32_t seed;
} uniform_instance;

static void write_message(const char* text, char* message, size_t capacity) {
  if (message != NULL && capacity > 0) {
    strncpy(message, text, capacity - 1);
    message[capacity - 1] = '\0';
  }
}

static intentnav_status uniform_create(const intentnav_selector_module_config* config,
                                       void** instance, char* message, size_t capacity) {
  uniform_instance* u;
  if (config->model_dir != NULL && strcmp(config->model_dir, "fail") == 0) {
    write_message("model directory 'fail' cannot be read", message, capacity);
    return INTENTNAV_ERROR_IO;
  }
  if (config->struct_size >=
          offsetof(intentnav_selector_module_config, options_yaml) + sizeof(config->options_yaml) &&
      config->options_yaml != NULL && strstr(config->options_yaml, "reject") != NULL) {
    write_message("unknown configuration key 'uniform.reject'", message, capacity);
    return INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY;
  }
  u = (uniform_instance*)malloc(sizeof(*u));
  if (u == NULL) return INTENTNAV_ERROR_OUT_OF_MEMORY;
  u->seed = config->seed;
  *instance = u;
  return INTENTNAV_OK;
}

static void uniform_destroy(void* instance) { free(instance); }

static int32_t uniform_wants_images(void* instance) {
  (void)instance;
  return 1;
}

static int32_t uniform_needs_image(void* instance, uint64_t image_id) {
  (void)instance;
  return (int32_t)(image_id & 1u);
}

static intentnav_status uniform_select(void* instance, const intentnav_selector_request* request,
                                       double* probabilities, char* message, size_t capacity) {
  size_t k;
  (void)instance;
  if (strcmp(request->goal, "fail") == 0) {
    write_message("asked to fail", message, capacity);
    return INTENTNAV_ERROR_SELECTOR_FAILED;
  }
  for (k = 0; k < request->candidate_count; ++k) {
    probabilities[k] = 1.0 / (double)request->candidate_count;
  }
  if (strcmp(request->goal, "invalid") == 0) probabilities[0] += 0.5;
  return INTENTNAV_OK;
}

/* Fixed stages, as a module talking to a server would report them (tests check the values). */
static int32_t uniform_last_timing(void* instance, intentnav_selector_module_timing* timing) {
  (void)instance;
  timing->encode_s = 0.001;
  timing->transport_s = 0.002;
  timing->parse_s = 0.0005;
  return 1;
}

/* Built a second time as "shorttable" (UNIFORM_SHORT_TABLE): the table of a module compiled
 * against the header before last_timing existed, which the host must still load. */
#ifdef UNIFORM_SHORT_TABLE
#define UNIFORM_TABLE_SIZE offsetof(intentnav_selector_module, last_timing)
#define UNIFORM_NAME "shorttable"
#define UNIFORM_TIMING NULL
#else
#define UNIFORM_TABLE_SIZE sizeof(intentnav_selector_module)
#define UNIFORM_NAME "uniform"
#define UNIFORM_TIMING uniform_last_timing
#endif
static const intentnav_selector_module kModule = {
    UNIFORM_TABLE_SIZE,   INTENTNAV_SELECTOR_MODULE_ABI_VERSION,
    UNIFORM_NAME,         "1.0",
    uniform_create,       uniform_destroy,
    uniform_wants_images, uniform_needs_image,
    uniform_select,       UNIFORM_TIMING};

INTENTNAV_API const intentnav_selector_module* intentnav_selector_module_entry(
    uint32_t host_abi_version) {
  return host_abi_version == INTENTNAV_SELECTOR_MODULE_ABI_VERSION ? &kModule : NULL;
}
