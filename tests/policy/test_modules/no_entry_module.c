/* A shared library named like a module but without the entry point (MODULE_VERSION). */
#include "intentnav/intentnav_export.h"

INTENTNAV_API int intentnav_something_else(void) { return 42; }
