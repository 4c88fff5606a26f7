/* A module built for a future module ABI: the host must refuse it (MODULE_VERSION). */
#include <stddef.h>

#include "intentnav/intentnav_selector_module.h"

static const intentnav_selector_module kModule = {sizeof(intentnav_selector_module),
                                                  INTENTNAV_SELECTOR_MODULE_ABI_VERSION + 1u,
                                                  "wrongabi",
                                                  "9.0",
                                                  NULL,
                                                  NULL,
                                                  NULL,
                                                  NULL,
                                                  NULL,
                                                  NULL};

INTENTNAV_API const intentnav_selector_module* intentnav_selector_module_entry(
    uint32_t host_abi_version) {
  (void)host_abi_version;
  return &kModule; /* ignores the host's version, as a careless module might */
}
