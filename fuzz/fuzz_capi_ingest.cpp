// C API ingest: a sequence of calls decoded from the fuzz bytes on one navigator (created
// once, reset per input so memory stays bounded and inputs are independent). Each op byte
// picks the entry point; the next bytes give stamps (forwards, repeated or backwards),
// sizes, strides, encodings, struct sizes, intrinsics and poses, with NaN / inf / huge
// values mixed in; the payload bytes fill the pixels, points and masks.
// Buffers are always as large as the sizes declared to the library (the documented
// precondition); only the declared values are hostile. INTENTNAV_ERROR_INTERNAL (an
// exception caught by the C API firewall) counts as a bug. Since 0.5 the depth, RGB and
// LiDAR inputs also carry data_size (the true buffer size) and masks mask_size (true, 0 or
// too small): with data_size set, a stride beyond the buffer (2^40, SIZE_MAX - 3, 4096 rows)
// is claimed too, and accepting it counts as a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "intentnav/intentnav.h"

using intentnav::fuzz::FuzzInput;

namespace {

intentnav_navigator* g_nav = nullptr;

void Check(intentnav_status st, const char* what) {
  static const bool verbose = std::getenv("INTENTNAV_FUZZ_VERBOSE") != nullptr;
  if (verbose) {
    std::fprintf(stderr, "%s: %s %s\n", what, intentnav_status_name(st),
                 st == INTENTNAV_OK ? "" : intentnav_last_error(g_nav));
  }
  if (st == INTENTNAV_ERROR_INTERNAL) {
    std::fprintf(stderr, "%s returned INTERNAL: %s\n", what, intentnav_last_error(g_nav));
    std::abort();
  }
}

// A stride far beyond any buffer the fuzzer hands over (with data_size set to the truth).
size_t HostileStride(uint8_t k, size_t row) {
  switch (k % 3) {
    case 0:
      return size_t{1} << 40;
    case 1:
      return SIZE_MAX - 3;
    default:
      return row * 4096;
  }
}

// A call that had to be refused (an over-claimed buffer) but succeeded: a bug.
void RequireRefused(bool must_refuse, intentnav_status st, const char* what) {
  if (must_refuse && st == INTENTNAV_OK) {
    std::fprintf(stderr, "%s was accepted\n", what);
    std::abort();
  }
}

double Stamp(FuzzInput& in, double* clock) {
  const uint8_t k = in.U8();
  switch (k % 8) {
    case 0:
      return *clock;  // repeated
    case 1:
      return *clock - 0.01 * (1 + (k >> 3));  // backwards
    case 2:
      return in.Double(10.0);  // anything, NaN included
    default:
      *clock += 0.001 * (1 + (k >> 3));
      return *clock;
  }
}

// Side lengths: mostly small, sometimes zero / negative / beyond the documented limits
// (buffers are sized only for the small ones; the library must reject the others first).
int32_t Side(FuzzInput& in, bool* small) {
  const uint8_t k = in.U8();
  *small = true;
  if (k < 200) return 1 + k % 48;
  *small = false;
  switch (k % 5) {
    case 0:
      return 0;
    case 1:
      return -1;
    case 2:
      return INT32_MIN;
    case 3:
      return 16385;
    default:
      return INT32_MAX;
  }
}

void Orientation(FuzzInput& in, double q[4]) {
  const uint8_t k = in.U8();
  if (k < 160) {  // a yaw rotation
    const double yaw = (k % 64) * 0.1;
    q[0] = std::cos(yaw / 2);
    q[1] = 0.0;
    q[2] = 0.0;
    q[3] = std::sin(yaw / 2);
  } else if (k < 200) {  // the optical frame looking along +x (z forward, y down)
    q[0] = 0.5;
    q[1] = -0.5;
    q[2] = 0.5;
    q[3] = -0.5;
  } else {
    for (int i = 0; i < 4; ++i) q[i] = in.Double(1.0);
  }
}

void Position(FuzzInput& in, double p[3]) {
  const uint8_t k = in.U8();
  if (k < 200) {
    p[0] = (k % 16) * 0.25;
    p[1] = (k / 16 % 8) * 0.25;
    p[2] = 0.0;
  } else {
    for (int i = 0; i < 3; ++i) p[i] = in.Double(1e3);
  }
}

void PushPose(FuzzInput& in, double* clock) {
  intentnav_pose p{};
  p.struct_size = in.U8() < 240 ? sizeof(p) : in.U8();
  p.stamp = Stamp(in, clock);
  Position(in, p.position);
  Orientation(in, p.orientation);
  Check(intentnav_navigator_push_pose(g_nav, &p), "push_pose");
}

void Intrinsics(FuzzInput& in, int32_t w, int32_t h, double* fx, double* fy, double* cx,
                double* cy) {
  if (in.U8() < 200) {
    *fx = *fy = 0.5 * (w > 0 ? w : 1);
    *cx = 0.5 * (static_cast<double>(w) - 1.0);
    *cy = 0.5 * (static_cast<double>(h) - 1.0);
  } else {
    *fx = in.Double(100.0);
    *fy = in.Double(100.0);
    *cx = in.Double(32.0);
    *cy = in.Double(32.0);
  }
}

void PushDepth(FuzzInput& in, double* clock) {
  intentnav_depth_frame f{};
  f.struct_size = in.U8() < 240 ? sizeof(f) : in.U8();
  f.stamp = Stamp(in, clock);
  bool small_w = true, small_h = true;
  f.width = Side(in, &small_w);
  f.height = Side(in, &small_h);
  const uint8_t enc = in.U8();
  f.encoding = enc < 250 ? enc % 2 : static_cast<int32_t>(enc);
  const size_t bpp = f.encoding == INTENTNAV_DEPTH_UINT16_MM ? 2 : 4;
  const uint8_t stride_k = in.U8();
  const size_t w = small_w ? static_cast<size_t>(f.width) : 1;
  const size_t h = small_h ? static_cast<size_t>(f.height) : 1;
  f.stride_bytes = stride_k < 200 ? 0 : (stride_k < 230 ? w * bpp + stride_k % 8 : stride_k % 8);
  Intrinsics(in, f.width, f.height, &f.fx, &f.fy, &f.cx, &f.cy);
  f.has_camera_pose = in.U8() & 1;
  if (f.has_camera_pose) {
    Position(in, f.camera_position);
    f.camera_position[2] = 0.88;
    Orientation(in, f.camera_orientation);
  }
  // As many bytes as the declared layout needs (tight or the given stride).
  const size_t stride = f.stride_bytes == 0 ? w * bpp : f.stride_bytes;
  const size_t need = (small_w && small_h) ? stride * (h - 1) + w * bpp : 0;
  std::vector<uint8_t> pixels(need + 1);
  // A short pattern from the input, repeated (so later ops still get bytes).
  const uint8_t fill = in.U8();
  const std::vector<uint8_t> pattern = in.Bytes(in.U8() % 64);
  for (size_t i = 0; i < need; ++i) {
    pixels[i] =
        pattern.empty()
            ? fill
            : static_cast<uint8_t>(pattern[i % pattern.size()] + fill * (i / pattern.size()));
  }
  if (bpp == 4 && (fill & 1) && need >= 4) {
    // Mostly plausible float depths instead of raw bytes.
    for (size_t i = 0; i + 4 <= need; i += 4) {
      const float d = 0.3f + static_cast<float>(pixels[i] % 64) * 0.08f;
      std::memcpy(&pixels[i], &d, 4);
    }
  }
  f.data = pixels.data();
  // data_size (0.5): the true size of the buffer, so any stride may be claimed.
  f.data_size = pixels.size();
  const bool hostile = stride_k >= 250 && f.struct_size >= sizeof(f);
  if (hostile) f.stride_bytes = HostileStride(stride_k, w * bpp);
  if (!(small_w && small_h) && (f.width > 0 && f.height > 0)) {
    // No documented maximum side for depth: a huge frame comes without data (NULL must be
    // refused), never with a buffer smaller than it declares.
    f.data = nullptr;
  }
  const intentnav_status st = intentnav_navigator_push_depth(g_nav, &f);
  Check(st, "push_depth");
  RequireRefused(hostile && f.height > 1, st, "push_depth with a stride beyond data_size");
}

void PushLidar(FuzzInput& in, double* clock) {
  intentnav_lidar_scan s{};
  s.struct_size = in.U8() < 240 ? sizeof(s) : in.U8();
  s.stamp = Stamp(in, clock);
  const uint8_t fk = in.U8();
  s.frame = fk < 250 ? fk % 2 : fk;
  const uint8_t n = in.U8();
  s.count = n;
  const uint8_t sk = in.U8();
  s.stride_floats = sk < 200 ? 0 : 3 + sk % 3;
  const size_t stride = s.stride_floats == 0 ? 3 : s.stride_floats;
  std::vector<float> pts(stride * s.count + 1);
  for (size_t i = 0; i < s.count; ++i) {
    for (size_t j = 0; j < stride; ++j) {
      const uint8_t k = in.U8();
      pts[i * stride + j] = k < 230 ? (static_cast<float>(k) - 115.0f) * 0.05f : in.Float(10.0f);
    }
  }
  s.points = pts.data();
  s.data_size = pts.size() * sizeof(float);  // 0.5: the true size
  if (sk == 255) {  // counts beyond the documented maximum: must be refused unread
    s.count = 4194305;
  }
  const bool hostile = sk == 254 && s.count > 1 && s.struct_size >= sizeof(s);
  if (hostile) s.stride_floats = size_t{1} << 40;
  const intentnav_status st = intentnav_navigator_push_lidar(g_nav, &s);
  Check(st, "push_lidar");
  RequireRefused(hostile, st, "push_lidar with a stride beyond data_size");
}

void PushRgb(FuzzInput& in, double* clock) {
  intentnav_rgb_frame f{};
  f.struct_size = in.U8() < 240 ? sizeof(f) : in.U8();
  f.stamp = Stamp(in, clock);
  bool small_w = true, small_h = true;
  f.width = Side(in, &small_w);
  f.height = Side(in, &small_h);
  const uint8_t enc = in.U8();
  f.encoding = enc < 250 ? enc % 2 : enc;
  f.panorama = (enc & 0x40) != 0;
  if (f.panorama && small_w && small_h && (enc & 0x20)) f.width = 2 * f.height;
  const size_t w = small_w ? static_cast<size_t>(f.width) : 1;
  const size_t h = small_h ? static_cast<size_t>(f.height) : 1;
  const uint8_t stride_k = in.U8();
  f.stride_bytes = stride_k < 200 ? 0 : (stride_k < 230 ? w * 3 + stride_k % 8 : stride_k % 8);
  if (in.U8() < 128) {
    f.fx = f.fy = f.cx = f.cy = 0.0;
  } else {
    Intrinsics(in, f.width, f.height, &f.fx, &f.fy, &f.cx, &f.cy);
  }
  const size_t stride = f.stride_bytes == 0 ? w * 3 : f.stride_bytes;
  const size_t need = (small_w && small_h) ? stride * (h - 1) + w * 3 : 0;
  std::vector<uint8_t> pixels(need + 1);
  const uint8_t fill = in.U8();
  for (size_t i = 0; i < need; ++i) pixels[i] = static_cast<uint8_t>(fill + i);
  f.data = pixels.data();
  f.data_size = pixels.size();  // 0.5: the true size
  const bool hostile = stride_k >= 250 && f.struct_size >= sizeof(f);
  if (hostile) f.stride_bytes = HostileStride(stride_k, w * 3);
  if (!(small_w && small_h) && (in.U8() & 1)) f.data = nullptr;
  const intentnav_status st = intentnav_navigator_push_rgb(g_nav, &f);
  Check(st, "push_rgb");
  RequireRefused(hostile && f.height > 1, st, "push_rgb with a stride beyond data_size");
}

void PushDetections(FuzzInput& in, double* clock) {
  static const char* kLabels[] = {"chair", "couch",        "sofa",  "bed",   "toilet", "tv_monitor",
                                  "plant", "potted_plant", "bench", "stool", "",       "unknown"};
  const double stamp = Stamp(in, clock);
  const uint8_t nk = in.U8();
  const size_t count = nk < 250 ? nk % 6 : (nk == 250 ? 1025 : nk % 6);
  const uint8_t ek = in.U8();
  // Element size: ours, ours + 8 (a newer caller), or something invalid.
  size_t element = sizeof(intentnav_detection);
  if (ek >= 200 && ek < 230) element += 8;
  if (ek >= 230) element = ek % 64;
  const size_t slots = count > 8 ? 8 : count;
  std::vector<std::string> labels(slots);
  std::vector<std::vector<uint8_t>> masks(slots);
  const size_t stored_element =
      element < sizeof(intentnav_detection) ? sizeof(intentnav_detection) : element;
  std::vector<unsigned char> storage(stored_element * (slots == 0 ? 1 : slots) + 16);
  for (size_t i = 0; i < slots; ++i) {
    intentnav_detection d{};
    d.struct_size = static_cast<uint32_t>(element);
    const uint8_t lk = in.U8();
    labels[i] = lk < 200 ? kLabels[lk % 12] : in.String(16);
    d.label = lk == 255 ? nullptr : labels[i].c_str();
    d.confidence = in.U8() < 220 ? in.U8() / 255.0 : in.Double(1.0);
    const uint8_t bk = in.U8();
    if (bk < 200) {
      d.x0 = in.U8() % 64;
      d.y0 = in.U8() % 48;
      d.x1 = d.x0 + 1 + in.U8() % 32;
      d.y1 = d.y0 + 1 + in.U8() % 32;
    } else {
      d.x0 = in.I32();
      d.y0 = in.I32();
      d.x1 = in.I32();
      d.y1 = in.I32();
    }
    // In double: the int64 product of two int32 spans can overflow.
    const double area = (static_cast<double>(d.x1) - d.x0) * (static_cast<double>(d.y1) - d.y0);
    if ((bk & 1) && d.x1 > d.x0 && d.y1 > d.y0 && area <= 65536) {
      masks[i].resize(static_cast<size_t>(area));
      const uint8_t m = in.U8();
      for (size_t j = 0; j < masks[i].size(); ++j) masks[i][j] = ((j * 7 + m) % 5) != 0;
      d.mask = masks[i].data();
      // mask_size (0.5): the truth, unknown (0), or less than the box (must be refused).
      d.mask_size = (bk & 2) ? masks[i].size() / 2 : ((bk & 4) ? 0 : masks[i].size());
    }
    std::memcpy(storage.data() + i * stored_element, &d, sizeof(d));
  }
  // Counts above the slots filled (1025) must be refused before anything is read.
  const auto* dets = reinterpret_cast<const intentnav_detection*>(storage.data());
  Check(intentnav_navigator_push_detections(g_nav, stamp, count == 0 && (ek & 1) ? nullptr : dets,
                                            count > slots ? count : slots),
        "push_detections");
}

void Outputs(FuzzInput& in, double* clock) {
  const uint8_t k = in.U8();
  switch (k % 8) {
    case 0: {
      size_t n = 0;
      Check(intentnav_navigator_update_frontiers(g_nav, &n), "update_frontiers");
      std::vector<intentnav_frontier> fr(n + 1);
      fr[0].struct_size = sizeof(intentnav_frontier);
      Check(intentnav_navigator_get_frontiers(g_nav, fr.data(), fr.size(), &n), "get_frontiers");
      size_t cells = 0;
      Check(intentnav_navigator_get_frontier_cells(g_nav, k >> 3, nullptr, 0, &cells),
            "get_frontier_cells");
      break;
    }
    case 1: {
      intentnav_window_info info{};
      info.struct_size = sizeof(info);
      const int32_t window = (k >> 3) % 3;
      if (intentnav_navigator_get_window(g_nav, window, &info) == INTENTNAV_OK && info.width > 0 &&
          info.height > 0 && info.width <= 2048 && info.height <= 2048) {
        std::vector<uint8_t> buf(static_cast<size_t>(info.width) * info.height);
        Check(
            intentnav_navigator_read_layer(g_nav, window, (k >> 5) % 5, buf.data(), buf.size(), 0),
            "read_layer");
      }
      break;
    }
    case 2: {
      static const char* kGoals[] = {"chair", "bed", "toilet", "couch", "plant", "nonsense"};
      Check(intentnav_navigator_set_goal(g_nav, kGoals[(k >> 3) % 6]), "set_goal");
      break;
    }
    case 3:
    case 4: {
      intentnav_update_result r{};
      r.struct_size = sizeof(r);
      const double now = (k & 0x80) ? in.Double(10.0) : *clock;
      Check(intentnav_navigator_update(g_nav, now, &r), "update");
      if (k & 0x40) Check(intentnav_navigator_wait_for_decision(g_nav, 2.0), "wait_for_decision");
      break;
    }
    case 5:
      Check(intentnav_navigator_request_decision(g_nav, (k >> 3) & 1), "request_decision");
      break;
    case 6: {
      intentnav_map_stats stats{};
      stats.struct_size = sizeof(stats);
      Check(intentnav_navigator_get_map_stats(g_nav, &stats), "get_map_stats");
      size_t n = 0;
      if (intentnav_navigator_get_candidate_count(g_nav, &n) == INTENTNAV_OK) {
        for (size_t i = 0; i <= n && i < 4; ++i) {
          intentnav_candidate c{};
          c.struct_size = sizeof(c);
          Check(intentnav_navigator_get_candidate(g_nav, i, &c), "get_candidate");
          int32_t w = 0, h = 0;
          Check(intentnav_navigator_get_candidate_image(g_nav, i, nullptr, 0, &w, &h),
                "get_candidate_image");
        }
      }
      size_t len = 0;
      Check(intentnav_navigator_get_prompt(g_nav, nullptr, 0, &len), "get_prompt");
      break;
    }
    default: {
      int32_t w = 0, h = 0;
      Check(intentnav_navigator_render_bev(g_nav, 1, nullptr, 0, &w, &h), "render_bev");
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  intentnav_set_log_callback([](int32_t, const char*, void*) {}, nullptr, INTENTNAV_LOG_ERROR);
  if (intentnav_navigator_create(nullptr, INTENTNAV_API_VERSION, &g_nav) != INTENTNAV_OK) {
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 16384) return 0;
  if (g_nav == nullptr) LLVMFuzzerInitialize(nullptr, nullptr);
  Check(intentnav_navigator_reset(g_nav), "reset");
  FuzzInput in(data, size);
  double clock = 1.0;
  for (int ops = 0; ops < 48 && !in.empty(); ++ops) {
    const uint8_t op = in.U8();
    switch (op % 6) {
      case 0:
        PushPose(in, &clock);
        break;
      case 1:
        PushDepth(in, &clock);
        break;
      case 2:
        PushLidar(in, &clock);
        break;
      case 3:
        PushRgb(in, &clock);
        break;
      case 4:
        PushDetections(in, &clock);
        break;
      default:
        Outputs(in, &clock);
        break;
    }
  }
  return 0;
}
