// Configuration text: the C API's intentnav_navigator_create (YAML text -> navigator), the
// C++ YAML loader (config::ParseNavigatorOptions + ValidateNavigatorOptions) and the CAN
// base configuration parser (can::ParseBaseConfig). The first byte picks the entry points;
// the rest is the YAML text. With mode bit 4 the same bytes also fill an intentnav_base_config
// (the struct form of the base configuration: limits, rates, timeouts with NaN / inf /
// negative values) for intentnav_base_create_with_transport on the simulator's base
// (libintentnav-sim), driven a few ticks. Properties: C++ and C agree on accept/reject, accepted
// options validate, and an accepted text never yields INTENTNAV_ERROR_INTERNAL. With mode bit 32
// the text is also written to a private temporary file and loaded with
// intentnav_navigator_create_from_file, which must agree with the text path; with bit 64 that file
// is first grown (sparse) past the 1 MiB limit, which must give CONFIG_FILE_REJECTED. No other file
// is opened (a fuzzed transport must not reach a real device).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

#include "fuzz_input.h"
#include "intentnav/can/base_config.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/intentnav.h"
#include "intentnav/intentnav_sim.h"
#include "intentnav/runtime/navigator_options.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  intentnav_set_log_callback([](int32_t, const char*, void*) {}, nullptr, INTENTNAV_LOG_ERROR);
  return 0;
}

namespace {

// The same text through a file: accepted exactly when the text is (a file past 1 MiB never).
void CheckFileLoad(const std::string& text, bool text_ok, bool oversized) {
  static const std::string path =
      "/tmp/intentnav_fuzz_capi_config_" + std::to_string(static_cast<long>(getpid())) + ".yaml";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;  // no writable /tmp: nothing to check
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                       (!oversized || ftruncate(fileno(f), (1 << 20) + 1 + text.size()) == 0);
  std::fclose(f);
  if (!written) return;
  intentnav_navigator* nav = nullptr;
  const intentnav_status st =
      intentnav_navigator_create_from_file(path.c_str(), INTENTNAV_API_VERSION, &nav);
  intentnav_navigator_destroy(nav);
  const intentnav_status want = oversized ? INTENTNAV_ERROR_CONFIG_FILE_REJECTED : st;
  if (st == INTENTNAV_ERROR_INTERNAL || st != want ||
      (!oversized && (st == INTENTNAV_OK) != text_ok)) {
    std::fprintf(stderr, "create_from_file (%s) disagrees with the text (%s)\n",
                 intentnav_status_name(st), text_ok ? "accepted" : "refused");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0 || size > 16384) return 0;
  static bool init = (LLVMFuzzerInitialize(nullptr, nullptr), true);
  (void)init;
  const uint8_t mode = data[0];
  // The C API takes a NUL-terminated string: text after an embedded NUL is not seen.
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string c_text(text.c_str());

  intentnav::runtime::NavigatorOptions options;
  const intentnav::Status cpp = intentnav::config::ParseNavigatorOptions(c_text, &options);
  if (cpp.ok() && !intentnav::config::ValidateNavigatorOptions(options).ok()) {
    std::fprintf(stderr, "parsed options do not validate\n");
    std::abort();
  }
  if ((mode & 3) != 3) {
    intentnav_navigator* nav = nullptr;
    const intentnav_status st =
        intentnav_navigator_create(c_text.c_str(), INTENTNAV_API_VERSION, &nav);
    if (st == INTENTNAV_ERROR_INTERNAL) {
      std::fprintf(stderr, "create returned INTERNAL: %s\n", intentnav_last_error(nullptr));
      std::abort();
    }
    if ((st == INTENTNAV_OK) != cpp.ok()) {
      std::fprintf(stderr, "C API (%s) and C++ parser (%s) disagree\n", intentnav_status_name(st),
                   cpp.message().c_str());
      std::abort();
    }
    if (st == INTENTNAV_OK && (mode & 4)) {
      // A few calls on the configured navigator.
      intentnav_pose p{};
      p.struct_size = sizeof(p);
      p.stamp = 1.0;
      p.orientation[0] = 1.0;
      (void)intentnav_navigator_push_pose(nav, &p);
      (void)intentnav_navigator_update_frontiers(nav, nullptr);
      (void)intentnav_navigator_set_goal(nav, "chair");
      intentnav_update_result r{};
      r.struct_size = sizeof(r);
      (void)intentnav_navigator_update(nav, 1.0, &r);
    }
    intentnav_navigator_destroy(nav);
  }
  if ((mode & 32) && (mode & 3) != 3) CheckFileLoad(c_text, cpp.ok(), (mode & 64) != 0);
  if (mode & 8) {
    intentnav::can::BaseConfig base;
    (void)intentnav::can::ParseBaseConfig(text, &base);
  }
  if (mode & 16) {
    // Only transports that reach no device: the simulator's base as a transport plug-in
    // ("sim" here), or strings that must fail.
    static const char* kTransports[] = {"sim", "", "bogus:x", "sim ", "SIM"};
    intentnav::fuzz::FuzzInput in(data + 1, size - 1);
    intentnav_base_config cfg;
    intentnav_base_config_init(&cfg);
    const uint8_t k = in.U8();
    if (k >= 240) cfg.struct_size = in.U8();
    cfg.protocol = (k & 0x80) ? static_cast<int32_t>(in.U32()) : (k & 1);
    cfg.transport = (k & 0x40) ? nullptr : kTransports[(k >> 1) % 5];
    const uint8_t fields = in.U8();
    double* d[] = {&cfg.max_vx,       &cfg.max_vy,          &cfg.max_wz,       &cfg.max_ax,
                   &cfg.max_ay,       &cfg.max_aw,          &cfg.command_rate, &cfg.command_timeout,
                   &cfg.pose_timeout, &cfg.feedback_timeout};
    for (int i = 0; i < 8; ++i) {
      if (fields & (1u << i)) *d[(i + in.U8()) % 10] = in.Double(1.0);
    }
    if (fields & 1) cfg.slcan_bitrate = in.U32();
    intentnav_base* base = nullptr;
    intentnav_sim_can_base* sim = nullptr;
    intentnav_status st = INTENTNAV_OK;
    if (cfg.transport != nullptr && std::strcmp(cfg.transport, "sim") == 0) {
      st = intentnav_sim_can_base_create(&cfg, INTENTNAV_API_VERSION, &sim);
      intentnav_can_transport plug{};
      if (st == INTENTNAV_OK) st = intentnav_sim_can_base_transport(sim, &plug);
      if (st == INTENTNAV_OK)
        st = intentnav_base_create_with_transport(&cfg, &plug, INTENTNAV_API_VERSION, &base);
    } else {
      st = intentnav_base_create(&cfg, INTENTNAV_API_VERSION, &base);
    }
    if (st == INTENTNAV_ERROR_INTERNAL) {
      std::fprintf(stderr, "base_create returned INTERNAL: %s\n", intentnav_last_error(nullptr));
      std::abort();
    }
    if (st == INTENTNAV_OK) {
      double now = 0.0;
      (void)intentnav_base_enable(base, now);
      for (int i = 0; i < 12 && !in.empty(); ++i) {
        now += 0.02;
        const uint8_t op = in.U8();
        if (op & 1)
          (void)intentnav_base_set_velocity(base, in.Double(), in.Double(), in.Double(), now);
        if ((op & 2) && sim != nullptr) (void)intentnav_sim_can_base_set(sim, op >> 4, op & 4);
        if ((op & 0x0C) == 0x0C) (void)intentnav_base_clear_fault(base, now);
        if (intentnav_base_tick(base, now) == INTENTNAV_ERROR_INTERNAL) std::abort();
        intentnav_base_status bs{};
        bs.struct_size = sizeof(bs);
        (void)intentnav_base_get_status(base, &bs);
      }
    }
    intentnav_base_destroy(base);
    intentnav_sim_can_base_destroy(sim);
  }
  return 0;
}
