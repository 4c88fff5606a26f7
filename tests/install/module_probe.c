/*
 * module_probe: checks, from the installed or packaged SDK, that the learned selector is a
 * module loaded on demand. Before any navigator asks for it no libtorch is mapped; a
 * navigator configured with `selection.selector: learned` maps libintentnav-learned.so.1
 * (its path is printed, so the caller can check which install it came from). With an
 * argument "missing" it expects MODULE_NOT_FOUND naming the package instead.
 * Usage: module_probe [missing]     Exit status 0 when the expectation holds.
 */
#include <intentnav/intentnav.h>
#include <stdio.h>
#include <string.h>

/* The first line of /proc/self/maps containing `needle`, copied into `path` ("" if none). */
static void mapped(const char* needle, char* path, size_t capacity) {
  char line[1024];
  FILE* maps = fopen("/proc/self/maps", "r");
  path[0] = '\0';
  if (maps == NULL) return;
  while (fgets(line, sizeof line, maps) != NULL) {
    char* hit = strstr(line, needle);
    char* slash = strchr(line, '/');
    if (hit != NULL && slash != NULL) {
      line[strcspn(line, "\n")] = '\0';
      strncpy(path, slash, capacity - 1);
      path[capacity - 1] = '\0';
      break;
    }
  }
  fclose(maps);
}

int main(int argc, char** argv) {
  const int expect_missing = argc > 1 && strcmp(argv[1], "missing") == 0;
  intentnav_navigator* nav = NULL;
  intentnav_status st;
  char path[512];
  mapped("libtorch", path, sizeof path);
  if (path[0] != '\0') {
    fprintf(stderr, "module_probe: libtorch mapped before any selector asked: %s\n", path);
    return 1;
  }
  st = intentnav_navigator_create("selection:\n  selector: learned\n", INTENTNAV_API_VERSION, &nav);
  if (expect_missing) {
    const char* msg = intentnav_last_error(NULL);
    if (st != INTENTNAV_ERROR_MODULE_NOT_FOUND || strstr(msg, "intentnav-learned") == NULL) {
      fprintf(stderr, "module_probe: expected MODULE_NOT_FOUND naming the package, got %s: %s\n",
              intentnav_status_name(st), msg);
      return 1;
    }
    printf("module_probe: %s\n", msg);
    return 0;
  }
  if (st != INTENTNAV_OK) {
    fprintf(stderr, "module_probe: create with the learned selector: %s: %s\n",
            intentnav_status_name(st), intentnav_last_error(NULL));
    return 1;
  }
  mapped("libintentnav-learned.so", path, sizeof path);
  printf("module_probe: learned module %s\n", path[0] ? path : "(not mapped)");
  intentnav_navigator_destroy(nav);
  return path[0] != '\0' ? 0 : 1;
}
