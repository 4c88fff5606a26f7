/*
 * The check harness shared by the C99 API tests (each test is its own executable, so the
 * counters and static helpers below exist once per test): CHECK / EXPECT_* macros that
 * count passes and failures and print the handle's and the thread's last error on failure.
 * Include after intentnav.h and the C standard headers.
 */
#ifndef INTENTNAV_TESTS_CAPI_CHECK_H_
#define INTENTNAV_TESTS_CAPI_CHECK_H_

static int g_passed = 0;
static int g_failed = 0;
static int g_verbose = 0;
/* Handle whose last error a failing CHECK prints (the section's main navigator). */
static const intentnav_navigator* g_nav = NULL;

static void copy_text(char* dst, size_t capacity, const char* src) {
  size_t n;
  if (src == NULL) src = "(null)";
  n = strlen(src);
  if (n >= capacity) n = capacity - 1;
  memcpy(dst, src, n);
  dst[n] = '\0';
}

static void report(int ok, const intentnav_navigator* nav, const char* file, int line,
                   const char* what) {
  char handle_error[1024], thread_error[1024];
  if (ok) {
    ++g_passed;
    return;
  }
  ++g_failed;
  copy_text(handle_error, sizeof handle_error, nav ? intentnav_last_error(nav) : "");
  copy_text(thread_error, sizeof thread_error, intentnav_last_error(NULL));
  fprintf(stderr,
          "%s:%d: CHECK failed: %s\n    intentnav_last_error: handle \"%s\", thread \"%s\"\n", file,
          line, what, handle_error, thread_error);
}

#define CHECK(expr) report((expr) ? 1 : 0, g_nav, __FILE__, __LINE__, #expr)

static void report_status(intentnav_status got, intentnav_status want,
                          const intentnav_navigator* nav, const char* file, int line,
                          const char* expr) {
  char what[1024];
  if (got == want) {
    ++g_passed;
    return;
  }
  snprintf(what, sizeof what, "%s returned %d (%s), expected %d (%s)", expr, (int)got,
           intentnav_status_name(got), (int)want, intentnav_status_name(want));
  report(0, nav, file, line, what);
}

/* expr must return `want`; on failure the last error of `nav` is printed. */
#define CHECK_STATUS(nav, expr, want) \
  report_status((expr), (want), (nav), __FILE__, __LINE__, #expr)
#define CHECK_OK(nav, expr) CHECK_STATUS(nav, expr, INTENTNAV_OK)

/* Puts a recognisable message into the handle's last error (a harmless failing getter), so
 * the next check can tell that a failing call recorded a fresh message of its own. */
static void prime_handle_error(const intentnav_navigator* nav, char* primer, size_t capacity) {
  size_t count = 0;
  const intentnav_status s =
      intentnav_navigator_get_frontier_cells(nav, SIZE_MAX - 12345u, NULL, 0, &count);
  report(s == INTENTNAV_ERROR_INDEX_OUT_OF_RANGE, nav, __FILE__, __LINE__,
         "priming the handle's last error");
  copy_text(primer, capacity, intentnav_last_error(nav));
}

/* The same for this thread's handle-less last error (an invalid log level changes nothing). */
static void prime_thread_error(char* primer, size_t capacity) {
  const intentnav_status s = intentnav_set_log_callback(NULL, NULL, 12345);
  report(s == INTENTNAV_ERROR_INVALID_ARGUMENT, NULL, __FILE__, __LINE__,
         "priming the thread's last error");
  copy_text(primer, capacity, intentnav_last_error(NULL));
}

static void check_message(const char* message, const char* primer, const char* needle,
                          const intentnav_navigator* nav, const char* file, int line,
                          const char* expr) {
  char what[1024];
  snprintf(what, sizeof what, "a fresh, non-empty intentnav_last_error after %s", expr);
  report(message[0] != '\0' && strcmp(message, primer) != 0, nav, file, line, what);
  if (needle != NULL) {
    snprintf(what, sizeof what, "intentnav_last_error after %s mentions \"%s\"", expr, needle);
    report(strstr(message, needle) != NULL, nav, file, line, what);
  }
  if (g_verbose) printf("    %s:%d: %s -> \"%s\"\n", file, line, expr, message);
}

/* A call on handle `nav` fails with `want`: the handle's last error is replaced by a
 * message (containing `needle` unless NULL) and the thread's handle-less one is untouched. */
#define EXPECT_ERROR_MSG(nav, expr, want, needle)                                  \
  do {                                                                             \
    char primer_[1024], thread_before_[1024], thread_after_[1024], message_[1024]; \
    prime_handle_error((nav), primer_, sizeof primer_);                            \
    copy_text(thread_before_, sizeof thread_before_, intentnav_last_error(NULL));  \
    report_status((expr), (want), (nav), __FILE__, __LINE__, #expr);               \
    copy_text(message_, sizeof message_, intentnav_last_error(nav));               \
    check_message(message_, primer_, (needle), (nav), __FILE__, __LINE__, #expr);  \
    copy_text(thread_after_, sizeof thread_after_, intentnav_last_error(NULL));    \
    report(strcmp(thread_before_, thread_after_) == 0, (nav), __FILE__, __LINE__,  \
           "the thread's handle-less last error is unchanged by " #expr);          \
  } while (0)
#define EXPECT_ERROR(nav, expr, want) EXPECT_ERROR_MSG(nav, expr, want, NULL)

/* A handle-less call (create, log setup, NULL navigator) fails with `want` and replaces this
 * thread's last error. */
#define EXPECT_THREAD_ERROR_MSG(expr, want, needle)                              \
  do {                                                                           \
    char primer_[1024], message_[1024];                                          \
    prime_thread_error(primer_, sizeof primer_);                                 \
    report_status((expr), (want), NULL, __FILE__, __LINE__, #expr);              \
    copy_text(message_, sizeof message_, intentnav_last_error(NULL));            \
    check_message(message_, primer_, (needle), NULL, __FILE__, __LINE__, #expr); \
  } while (0)
#define EXPECT_THREAD_ERROR(expr, want) EXPECT_THREAD_ERROR_MSG(expr, want, NULL)

#endif /* INTENTNAV_TESTS_CAPI_CHECK_H_ */
