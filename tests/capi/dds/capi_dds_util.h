/*
 * Shared by the C99 tests of the DDS adapters' C API (include after intentnav_dds.h,
 * capi_check.h and the POSIX headers; define _POSIX_C_SOURCE 200809L first): the loopback
 * domain every handle of the tests uses (interface lo, no multicast, peer 127.0.0.1, a
 * discovery tag of this process, so concurrent test runs never meet), the monotonic clock,
 * sleeping and the peer processes.
 */
#ifndef INTENTNAV_TESTS_CAPI_DDS_UTIL_H_
#define INTENTNAV_TESTS_CAPI_DDS_UTIL_H_

static char g_tag[64];

static void init_tag(void) { snprintf(g_tag, sizeof g_tag, "intentnav-capi-%ld", (long)getpid()); }

/* Loopback only: "ParticipantIndex auto" follows from the peers / no multicast. */
static void loopback(intentnav_dds_domain* d, uint32_t domain_id) {
  d->domain_id = domain_id;
  d->network_interface = "lo";
  d->allow_multicast = 0;
  d->peers = "127.0.0.1";
  d->discovery_tag = g_tag;
}

/* CLOCK_MONOTONIC seconds: the tests' `now`, and the peer's clock too. */
static double monotonic(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_s(double s) {
  struct timespec ts;
  ts.tv_sec = (time_t)s;
  ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
  nanosleep(&ts, NULL);
}

/* Sleeps until the monotonic clock reaches t. */
static void sleep_until(double t) {
  const double d = t - monotonic();
  if (d > 0.0) sleep_s(d);
}

/* Starts a peer ("<exe> <args>") and reads its first line, which must be "ready". */
static FILE* start_peer(const char* exe, const char* args, int expect_ready) {
  char cmd[1024], line[256];
  FILE* peer;
  snprintf(cmd, sizeof cmd, "'%s' %s", exe, args);
  peer = popen(cmd, "r");
  CHECK(peer != NULL);
  if (peer == NULL || !expect_ready) return peer;
  CHECK(fgets(line, sizeof line, peer) != NULL && strncmp(line, "ready", 5) == 0);
  return peer;
}

/* The status must be `want`; otherwise the handle's (or the thread's) DDS error is printed. */
#define CHECK_DDS(expr, want, last_error_fn, handle)                                      \
  do {                                                                                    \
    const intentnav_status s_ = (expr);                                                   \
    if (s_ != (want)) fprintf(stderr, "    dds last error: %s\n", last_error_fn(handle)); \
    CHECK_STATUS(NULL, s_, want);                                                         \
  } while (0)

#endif /* INTENTNAV_TESTS_CAPI_DDS_UTIL_H_ */
