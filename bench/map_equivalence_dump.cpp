// Bit-identity probe for the map update and frontier extraction: runs fixed sequences of
// depth frames (apartment sweeps, a procedural house, tilted cameras, both encodings,
// punched holes and noise) and LiDAR scans, and writes every layer of the grid and every
// frontier (cells, sizes, representatives, order) to one binary file. Two builds produce
// the same file exactly when they produce the same maps and frontiers, so an optimisation
// is checked with `cmp old.bin new.bin` (docs/performance.md).
// Run: build/bench/intentnav_map_equivalence_dump out.bin
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <vector>

#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/map/lidar_integrator.h"
#include "intentnav/sim/world/box_scene.h"
#include "intentnav/sim/world/house.h"
#include "map_scenes.h"

namespace {

using namespace intentnav;

// FNV-1a of everything written, printed per section so a difference can be located.
struct Dump {
  std::FILE* file = nullptr;
  uint64_t hash = 1469598103934665603ull;
  void Bytes(const void* p, std::size_t n) {
    std::fwrite(p, 1, n, file);
    const auto* b = static_cast<const uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ull;
  }
  template <typename T>
  void Value(const T& v) {
    Bytes(&v, sizeof(v));
  }
};

// Deterministic noise (no std distributions: identical on every platform).
struct Lcg {
  uint32_t s;
  uint32_t Next() { return s = s * 1664525u + 1013904223u; }
};

Pose3 Body(double x, double y, double yaw) { return PoseFromXyzRpy(x, y, 0, 0, 0, yaw); }
Pose3 Camera(const Pose3& body, double height, double pitch, double roll) {
  return body * OpticalFrameOf(PoseFromXyzRpy(0, 0, height, roll, pitch, 0));
}

void DumpMap(const map::BevMap& m, Dump* d) {
  map::CellRect b;
  const bool any = m.grid().AllocatedBounds(&b);
  d->Value(any);
  if (!any) return;
  d->Value(b);
  std::vector<uint8_t> buf(b.area());
  m.ReadFlags(b, buf.data(), b.cols);
  d->Bytes(buf.data(), buf.size());
  for (int l = 0; l < 4; ++l) {
    m.ReadLayer(b, static_cast<map::Layer>(l), buf.data(), b.cols);
    d->Bytes(buf.data(), buf.size());
  }
}

void DumpFrontiers(const map::BevMap& m, frontier::FrontierExtractor* fx, Dump* d) {
  std::vector<frontier::Frontier> out;
  for (const map::CellRect& w : {m.LocalWindow(), m.GlobalWindow()}) {
    const Status s = fx->Extract(m, w, &out);
    d->Value(static_cast<int>(s.code()));
    d->Value(out.size());
    for (const frontier::Frontier& f : out) {
      d->Value(f.position.x());
      d->Value(f.position.y());
      d->Value(f.cell);
      d->Value(f.size);
      d->Value(f.cells.size());
      d->Bytes(f.cells.data(), f.cells.size() * sizeof(map::CellIndex));
    }
  }
}

void DumpStats(const map::DepthIntegrationStats& st, Dump* d) {
  d->Value(st.valid_pixels);
  d->Value(st.floor_points);
  d->Value(st.obstacle_points);
  d->Value(st.near_field_bins);
}

struct Frame {
  double x, y, yaw, height, pitch, roll;
};

// Depth frames along `frames`; every frame is integrated as float32 and (into a second map)
// as uint16 mm with holes, noise and invalid values, and both maps and their frontiers are
// dumped after every `every` frames.
void RunDepth(const char* name, const sim::BoxScene& scene, const std::vector<Frame>& frames,
              int every, Dump* d) {
  const map::PinholeIntrinsics k = map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);
  map::BevMap clean, noisy;
  map::DepthIntegrator a, b;
  frontier::FrontierExtractor fx;
  std::vector<float> depth;
  std::vector<uint16_t> mm;
  Lcg rng{12345};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const Pose3 body = Body(f.x, f.y, f.yaw);
    const Pose3 cam = Camera(body, f.height, f.pitch, f.roll);
    scene.RenderDepth(cam, k, 640, 480, 10.0, &depth);
    clean.UpdateAgent(body);
    noisy.UpdateAgent(body);
    map::DepthIntegrationStats st;
    (void)a.Integrate({depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres}, k, cam, body,
                      &clean, &st);
    DumpStats(st, d);
    mm.resize(depth.size());
    for (std::size_t p = 0; p < depth.size(); ++p) {
      const uint32_t r = rng.Next() >> 8;
      float v = depth[p] * (1.0f + ((r & 1023) - 512) * 2e-5f);
      if ((r >> 10) % 23 == 0) v = 0.0f;   // missing returns: hole filling
      if ((r >> 10) % 97 == 1) v = 20.0f;  // out of range
      mm[p] = static_cast<uint16_t>(v * 1000.0f);
    }
    (void)b.Integrate({mm.data(), 640, 480, 0, map::DepthEncoding::kUint16Millimetres}, k, cam,
                      body, &noisy, &st);
    DumpStats(st, d);
    if ((i + 1) % every == 0 || i + 1 == frames.size()) {
      DumpMap(clean, d);
      DumpMap(noisy, d);
      DumpFrontiers(clean, &fx, d);
      DumpFrontiers(noisy, &fx, d);
    }
  }
  std::printf("%-24s %016" PRIx64 "\n", name, d->hash);
}

void RunLidar(const sim::BoxScene& scene, Dump* d) {
  map::BevMap m;
  frontier::FrontierExtractor fx;
  for (const double sector : {79.0 * M_PI / 180.0, 2.0 * M_PI}) {
    map::LidarIntegratorOptions o;
    o.sector = sector;
    map::LidarIntegrator li(o);
    sim::LidarModel model;
    std::vector<float> pts;
    for (int i = 0; i < 8; ++i) {
      const Pose3 body = Body(-2.0 + 1.3 * i, -1.0 + 0.4 * (i % 3), 0.7 * i);
      const Pose3 sensor = body * PoseFromXyzRpy(0, 0, 0.5, 0, 0, 0);
      scene.RenderLidar(sensor, model, &pts);
      m.UpdateAgent(body);
      (void)li.Integrate({pts.data(), pts.size() / 3, 3, map::PointFrame::kSensor}, sensor, body,
                         &m);
    }
    DumpMap(m, d);
    DumpFrontiers(m, &fx, d);
  }
  std::printf("%-24s %016" PRIx64 "\n", "lidar", d->hash);
}

// The fully explored hall of BM_FrontiersFullyExplored1344, plus agent moves.
void RunHall(Dump* d) {
  map::BevMap m;
  bench::StampExploredHall(&m);
  frontier::FrontierExtractor fx;
  for (const double x : {0.0, 12.3, -25.0}) {
    m.UpdateAgent(Body(x, 0.5 * x, 0));
    DumpFrontiers(m, &fx, d);
  }
  DumpMap(m, d);
  std::printf("%-24s %016" PRIx64 "\n", "hall", d->hash);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s out.bin\n", argv[0]);
    return 2;
  }
  Dump d;
  d.file = std::fopen(argv[1], "wb");
  if (!d.file) return 1;

  const sim::BoxScene apartment = sim::MakeApartmentScene();
  std::vector<Frame> sweeps;  // the benchmark's mapped apartment: 12-step sweeps at 6 stops
  for (const auto& p : bench::kSweepStops) {
    for (int k = 0; k < 12; ++k) sweeps.push_back({p[0], p[1], k * M_PI / 6, 0.88, 0, 0});
  }
  sweeps.push_back({-1.0, -1.0, 0.3, 0.88, 0, 0});  // BM_DepthFrame's frame
  RunDepth("apartment sweeps", apartment, sweeps, 12, &d);

  std::vector<Frame> tilted;  // pitch, roll and height: rays and bands off the easy case
  for (int i = 0; i < 24; ++i) {
    tilted.push_back({-2.5 + 0.45 * i, -1.5 + 0.15 * (i % 7), 0.37 * i, 0.5 + 0.05 * (i % 9),
                      (i % 5 - 2) * 0.08, (i % 3 - 1) * 0.05});
  }
  RunDepth("apartment tilted", apartment, tilted, 4, &d);

  const sim::House house = sim::GenerateHouse(100003);
  std::vector<Frame> walk;
  const Eigen::Vector2d c = 0.5 * (house.bounds_min + house.bounds_max);
  for (int i = 0; i < 30; ++i) {
    walk.push_back(
        {c.x() + 3.0 * std::cos(0.2 * i), c.y() + 2.0 * std::sin(0.3 * i), 0.5 * i, 0.88, 0, 0});
  }
  RunDepth("house 100003", house.scene, walk, 5, &d);

  RunLidar(apartment, &d);
  RunHall(&d);
  std::fclose(d.file);
  return 0;
}
