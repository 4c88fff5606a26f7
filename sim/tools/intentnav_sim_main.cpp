// intentnav-sim: tools around the synthetic worlds.
//   intentnav-sim house    --seed 7 --out house.png             top-down PNG of a house
//   intentnav-sim render   --seed 7 --out-prefix out/frame      RGB / depth / semantic PNGs
//   intentnav-sim episodes --split val --out val.json            ObjectNav episode dataset
//   intentnav-sim run      --episodes val.json --policy oracle   step agents, record, score
//   intentnav-sim score    --episodes val.json --replay r.json   score recorded trajectories
//   intentnav-sim bench    --selector nearest --jobs 2            closed-loop benchmark with the
//                                                                  SDK's Navigator in the loop
//   intentnav-sim demos    --split train --houses 40 --out demos  human-like demonstrations
//   intentnav-sim label    --episodes E --demos D --out corpus    intent labels -> corpus shard
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "intentnav/core/log.h"
#include "intentnav/policy/selector.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/benchmark/benchmark_report.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_appearance.h"
#include "intentnav/sim/world/house_render.h"
#include "intentnav/sim/world/scene_renderer.h"
#include "intentnav/sim/world/sensor_noise.h"
#include "intentnav/sim/world/simulated_detector.h"

namespace intentnav::sim::tools {

int Fail(const Status& s) {
  std::fprintf(stderr, "error: %s: %s\n", StatusCodeName(s.code()), s.message().c_str());
  return 1;
}

// configs/habitat_sim.yaml next to the working directory or the binary (build trees and
// installs); empty when none is found.
std::string FindDefaultConfig(const char* argv0) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates = {fs::path("configs") / "habitat_sim.yaml"};
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv0, ec);
  if (!exe.empty()) {
    const fs::path dir = exe.parent_path();
    for (const fs::path& up : {dir.parent_path().parent_path(), dir.parent_path(), dir})
      candidates.push_back(up / "configs" / "habitat_sim.yaml");
    candidates.push_back(dir.parent_path() / "share" / "intentnav" / "configs" /
                         "habitat_sim.yaml");
  }
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  }
  return {};
}

}  // namespace intentnav::sim::tools

namespace {

using namespace intentnav;
using namespace intentnav::sim;

using tools::Fail;
using tools::FindDefaultConfig;

int HouseCommand(uint32_t seed, const std::string& out, double mpp) {
  const House house = GenerateHouse(seed);
  std::printf("house seed %u (split %s): %zu rooms, cell %.2f m, grid %dx%d\n", house.seed,
              SeedSplitName(SplitOfSeed(house.seed)), house.rooms.size(), house.cell_size,
              house.grid_width, house.grid_height);
  for (size_t r = 0; r < house.rooms.size(); ++r) {
    std::printf("  room %zu: %-12s %6.1f m^2\n", r, RoomTypeName(house.rooms[r].type),
                house.rooms[r].area);
  }
  size_t exterior = 0, open = 0;
  for (const Door& d : house.doors) {
    exterior += d.room_b < 0 ? 1 : 0;
    open += d.open_plan ? 1 : 0;
  }
  std::printf("doors: %zu (%zu exterior, %zu open-plan)\n", house.doors.size(), exterior, open);
  std::map<std::string, int> per_category;
  for (const PlacedObject& o : house.objects) ++per_category[o.category];
  std::printf("objects: %zu\n", house.objects.size());
  for (const auto& [cat, n] : per_category) std::printf("  %-16s %d\n", cat.c_str(), n);
  std::printf("total area: %.1f m^2\n", house.total_area);
  const cv::Mat img = RenderHouseTopDown(house, mpp);
  if (!cv::imwrite(out, img)) return Fail(Status(StatusCode::kIo, "cannot write " + out));
  std::printf("wrote %s (%dx%d)\n", out.c_str(), img.cols, img.rows);
  return 0;
}

// A pose in the middle of the largest room, on a navigable cell, looking at the house centre.
AgentState DefaultViewpoint(const House& house, const WorldGrid& grid) {
  std::size_t best = 0;
  for (std::size_t r = 1; r < house.rooms.size(); ++r) {
    if (house.rooms[r].area > house.rooms[best].area) best = r;
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const GridCell& cell : house.rooms[best].cells) {
    c += Eigen::Vector2d((cell.i + 0.5) * house.cell_size, (cell.j + 0.5) * house.cell_size);
  }
  c /= std::max<std::size_t>(1, house.rooms[best].cells.size());
  Eigen::Vector2d p = c;
  for (double r = 0.0; r < 3.0 && !grid.Navigable(p.x(), p.y()); r += 0.05) {
    for (int k = 0; k < 16 && !grid.Navigable(p.x(), p.y()); ++k)
      p = c + r * Eigen::Vector2d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8));
  }
  const Eigen::Vector2d centre = 0.5 * (house.bounds_min + house.bounds_max);
  const Eigen::Vector2d d = centre - p;
  return AgentState{p, d.norm() > 0.5 ? std::atan2(d.y(), d.x()) : 0.0};
}

int RenderCommand(uint32_t seed, const std::string& prefix, double x, double y, double yaw,
                  bool noise) {
  const House house = GenerateHouse(seed);
  WorldGrid grid;
  if (const Status s =
          BuildWorldGrid(house.scene, house.bounds_min, house.bounds_max, AgentBody{}, &grid);
      !s.ok())
    return Fail(s);
  AgentState at = DefaultViewpoint(house, grid);
  if (std::isfinite(x) && std::isfinite(y)) at.position = Eigen::Vector2d(x, y);
  if (std::isfinite(yaw)) at.yaw = yaw;
  const HouseAppearance look = MakeHouseAppearance(house);
  SceneRenderer renderer(house.scene, look.boxes, look.regions);
  const Pose3 cam =
      OpticalFrameOf(PoseFromXyzRpy(at.position.x(), at.position.y(), 0.88, 0, 0, at.yaw));
  const map::PinholeIntrinsics k = map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);
  RenderedFrame f;
  renderer.Render(cam, k, 640, 480, DepthClip{}, &f);
  std::mt19937 rng(seed);
  if (noise) {
    DepthNoiseOptions o;
    o.enabled = true;
    ApplyDepthNoise(o, &rng, &f);
  }
  const std::vector<Detection> dets =
      SimulateDetections(f, HouseObjectCategories(), 0.0, DetectorOptions{}, &rng);

  cv::Mat rgb(480, 640, CV_8UC3, f.rgb.data()), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat depth8(480, 640, CV_8UC1), depth_color;
  for (int i = 0; i < 640 * 480; ++i)
    depth8.data[i] = static_cast<uint8_t>(std::min(255.0f, f.depth[i] / 5.0f * 255.0f));
  cv::applyColorMap(depth8, depth_color, cv::COLORMAP_TURBO);
  cv::Mat semantic(480, 640, CV_8UC3);
  for (int i = 0; i < 640 * 480; ++i) {
    const uint32_t id = static_cast<uint32_t>(f.instance[i]);
    const uint32_t h = id == 0 ? 0 : (id * 2654435761u);
    semantic.at<cv::Vec3b>(i / 640, i % 640) =
        id == 0 ? cv::Vec3b(40, 40, 40)
                : cv::Vec3b(64 + (h & 191), 64 + ((h >> 8) & 191), 64 + ((h >> 16) & 191));
  }
  cv::Mat boxes = bgr.clone();
  for (const Detection& d : dets) {
    cv::rectangle(boxes, cv::Rect(d.x0, d.y0, d.x1 - d.x0, d.y1 - d.y0), cv::Scalar(0, 255, 255),
                  1);
    char text[96];
    std::snprintf(text, sizeof text, "%s %.2f", d.label.c_str(), d.confidence);
    cv::putText(boxes, text, cv::Point(d.x0 + 2, std::max(10, d.y0 + 12)), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 255, 255), 1);
  }
  cv::Mat triplet;
  cv::hconcat(std::vector<cv::Mat>{boxes, depth_color, semantic}, triplet);
  const std::string files[] = {prefix + "_rgb.png", prefix + "_depth.png", prefix + "_semantic.png",
                               prefix + "_triplet.png"};
  const cv::Mat* images[] = {&bgr, &depth_color, &semantic, &triplet};
  for (int i = 0; i < 4; ++i) {
    if (!cv::imwrite(files[i], *images[i]))
      return Fail(Status(StatusCode::kIo, "cannot write " + files[i]));
  }
  std::printf("house %u, camera at (%.2f, %.2f) yaw %.2f rad, %zu detections\n", seed,
              at.position.x(), at.position.y(), at.yaw, dets.size());
  for (const Detection& d : dets)
    std::printf("  %-16s %.2f  box [%d %d %d %d]  depth %.2f m\n", d.label.c_str(), d.confidence,
                d.x0, d.y0, d.x1, d.y1, d.depth);
  std::printf("wrote %s (RGB with detections | depth | instances)\n", files[3].c_str());
  return 0;
}

int EpisodesCommand(const std::string& split, int houses, int per_house, const std::string& out) {
  uint32_t begin = 0, end = 0;
  const Status range = SplitSeeds(split, &begin, &end);
  if (!range.ok()) return Fail(range);
  if (houses > 0) end = std::min<uint32_t>(end, begin + static_cast<uint32_t>(houses));
  std::vector<Episode> all;
  for (uint32_t seed = begin; seed < end; ++seed) {
    const House house = GenerateHouse(seed);
    std::vector<Episode> eps;
    if (const Status s = GenerateEpisodes(house, per_house, 0, EpisodeOptions{}, &eps); !s.ok())
      return Fail(s);
    all.insert(all.end(), eps.begin(), eps.end());
    if ((seed - begin + 1) % 10 == 0 || seed + 1 == end) {
      std::printf("  [%3u%%] house %u / %u, %zu episodes\n",
                  100 * (seed - begin + 1) / (end - begin), seed - begin + 1, end - begin,
                  all.size());
      std::fflush(stdout);
    }
  }
  if (const Status s = SaveEpisodes(out, all); !s.ok()) return Fail(s);
  std::printf("wrote %zu %s episodes to %s\n", all.size(), split.c_str(), out.c_str());
  return 0;
}

void PrintAggregate(const std::vector<EpisodeMetrics>& metrics) {
  AggregateMetrics a;
  if (!Aggregate(metrics, &a).ok()) return;
  std::printf(
      "%d episodes: SR %.1f  SPL %.1f  SoftSPL %.1f  DTG %.2f m (%d unreachable)  LSR %.3f  PMR "
      "%.3f\n",
      a.episodes, a.success_rate, a.spl, a.soft_spl, a.dtg, a.dtg_unreachable, a.lsr, a.pmr);
}

int RunCommand(const std::string& episodes_path, const std::string& policy, const std::string& mode,
               int limit, const std::string& out) {
  std::vector<Episode> episodes;
  if (const Status s = LoadEpisodes(episodes_path, &episodes); !s.ok()) return Fail(s);
  if (limit > 0 && static_cast<std::size_t>(limit) < episodes.size()) episodes.resize(limit);
  std::vector<RecordedEpisode> recorded;
  std::vector<EpisodeMetrics> metrics;
  std::map<uint32_t, std::pair<House, WorldGrid>> houses;
  std::mt19937 rng(1);
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const Episode& e = episodes[i];
    auto it = houses.find(e.house_seed);
    if (it == houses.end()) {
      if (houses.size() > 8) houses.clear();  // bounded cache
      House h = GenerateHouse(e.house_seed);
      WorldGrid g;
      if (const Status s = BuildWorldGrid(h.scene, h.bounds_min, h.bounds_max, AgentBody{}, &g);
          !s.ok())
        return Fail(s);
      it = houses.emplace(e.house_seed, std::make_pair(std::move(h), std::move(g))).first;
    }
    const WorldGrid& grid = it->second.second;
    eval::GeodesicField field;
    if (const Status s = GoalField(grid, e, &field); !s.ok()) return Fail(s);
    RecordedEpisode rec;
    Status s;
    if (mode == "discrete") {
      DiscretePolicy p;
      if (policy == "oracle") {
        p = MakeOracleDiscretePolicy(grid, field);
      } else if (policy == "random") {
        // Forward until blocked, then a random turn; never STOPs (a lower bound).
        p = [&rng](const AgentState&, int32_t, bool collided) {
          if (!collided && rng() % 8 != 0) return Action::kMoveForward;
          return rng() % 2 ? Action::kTurnLeft : Action::kTurnRight;
        };
      } else {
        return Fail(Status(StatusCode::kInvalidArgument, "policy must be oracle or random"));
      }
      s = RunDiscreteEpisode(grid, e, p, &rec);
    } else if (mode == "continuous") {
      // Velocity wander for a wheeled base: 0.5 m/s ahead, turn in place when blocked.
      s = RunContinuousEpisode(
          grid, e, WheeledMecanumProfile(), 0.2, 250,
          [&rng](const AgentState&, int32_t, bool collided) {
            return collided ? Eigen::Vector3d(0, 0, rng() % 2 ? 1.2 : -1.2)
                            : Eigen::Vector3d(0.5, 0, 0.1 * (static_cast<int>(rng() % 3) - 1));
          },
          &rec);
    } else {
      return Fail(Status(StatusCode::kInvalidArgument, "mode must be discrete or continuous"));
    }
    if (!s.ok()) return Fail(s);
    EpisodeMetrics m;
    if (const Status ss = ScoreEpisode(grid, e, rec, &m); !ss.ok()) return Fail(ss);
    std::printf("  [%3zu/%zu] %-32s %-10s steps %4zu  %s  SPL %.2f  DTG %.2f\n", i + 1,
                episodes.size(), e.episode_id.c_str(), e.object_category.c_str(),
                rec.steps.size() - 1, m.success ? "success" : "failure", m.spl, m.dtg);
    recorded.push_back(std::move(rec));
    metrics.push_back(m);
  }
  PrintAggregate(metrics);
  if (!out.empty()) {
    if (const Status s = SaveReferenceReplay(out, recorded); !s.ok()) return Fail(s);
    std::printf("wrote %s (reference_replay)\n", out.c_str());
  }
  return 0;
}

int ScoreCommand(const std::string& episodes_path, const std::string& replay_path) {
  std::vector<Episode> episodes;
  std::vector<RecordedEpisode> replays;
  if (const Status s = LoadEpisodes(episodes_path, &episodes); !s.ok()) return Fail(s);
  if (const Status s = LoadReferenceReplay(replay_path, &replays); !s.ok()) return Fail(s);
  std::map<std::string, const Episode*> by_id;
  for (const Episode& e : episodes) by_id[e.episode_id] = &e;
  std::vector<EpisodeMetrics> metrics;
  for (const RecordedEpisode& r : replays) {
    const auto it = by_id.find(r.episode_id);
    if (it == by_id.end())
      return Fail(Status(StatusCode::kInvalidArgument,
                         "episode " + r.episode_id + " is not in " + episodes_path));
    const House h = GenerateHouse(it->second->house_seed);
    WorldGrid g;
    if (const Status s = BuildWorldGrid(h.scene, h.bounds_min, h.bounds_max, AgentBody{}, &g);
        !s.ok())
      return Fail(s);
    EpisodeMetrics m;
    if (const Status s = ScoreEpisode(g, *it->second, r, &m); !s.ok()) return Fail(s);
    metrics.push_back(m);
  }
  PrintAggregate(metrics);
  return 0;
}

int BenchCommand(BenchmarkRequest req) {
  BenchmarkOptions options;
  std::vector<Episode> episodes;
  if (const Status s = PrepareBenchmark(req, &options, &episodes); !s.ok()) return Fail(s);
  if (options.jobs > 1) cv::setNumThreads(1);  // the workers already use the cores
  std::fprintf(stderr, "bench: %zu episodes, selector %s, config %s, %d job%s, step %.2f s%s",
               episodes.size(), req.selector.c_str(),
               req.config.empty() ? "(built-in defaults)" : req.config.c_str(), options.jobs,
               options.jobs == 1 ? "" : "s", req.step_seconds,
               req.sensor_noise ? ", sensor noise on" : "");
  std::fprintf(stderr, "\n");
  const bool tty = isatty(fileno(stderr)) != 0;
  int last_bucket = -1;
  const auto progress = [&](const BenchmarkProgress& p) {
    const std::string line = FormatProgressLine(p);
    if (tty) {
      std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), p.done == p.total ? "\n" : "");
    } else {
      const int bucket = p.total > 0 ? 20 * p.done / p.total : 20;
      if (bucket == last_bucket && p.done != p.total) return;
      last_bucket = bucket;
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  };
  BenchmarkResult result;
  if (const Status s = RunBenchmark(episodes, options, &result, progress); !s.ok()) {
    if (tty) std::fprintf(stderr, "\n");
    return Fail(s);
  }
  std::printf("%s\n%s\n%s", FormatResultsTable(result).c_str(),
              FormatFailureTable(result.ends).c_str(), FormatLatencyTable(result).c_str());
  if (!options.out_dir.empty()) {
    const std::string json = (std::filesystem::path(options.out_dir) / "results.json").string();
    if (const Status s = WriteBenchmarkJson(result, &req, json); !s.ok()) return Fail(s);
    int maps = 0, videos = 0;
    for (const BenchmarkEpisode& e : result.episodes) {
      maps += e.map_png.empty() ? 0 : 1;
      videos += e.video.empty() ? 0 : 1;
    }
    std::printf("wrote %s, %d final-map PNGs, %d video%s to %s\n", json.c_str(), maps, videos,
                videos == 1 ? "" : "s", options.out_dir.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"IntentNav synthetic worlds"};
  app.require_subcommand(1);
  uint32_t seed = 0;
  std::string out = "house.png", prefix = "frame", split = "val", episodes = "episodes.json",
              replay, policy = "oracle", mode = "discrete";
  double mpp = 0.02, x = NAN, y = NAN, yaw = NAN;
  int houses = 0, per_house = 5, limit = 0;
  bool noise = false;
  CLI::App* house_cmd =
      app.add_subcommand("house", "generate a procedural house, write a top-down PNG");
  house_cmd->add_option("--seed", seed, "house seed")->required();
  house_cmd->add_option("--out", out, "output PNG path");
  house_cmd->add_option("--mpp", mpp, "metres per pixel")->check(CLI::PositiveNumber);
  CLI::App* render_cmd = app.add_subcommand(
      "render", "render RGB, depth and semantic frames with simulated detections");
  render_cmd->add_option("--seed", seed, "house seed")->required();
  render_cmd->add_option("--out-prefix", prefix, "output path prefix");
  render_cmd->add_option("--x", x, "camera x (m); default: the largest room");
  render_cmd->add_option("--y", y, "camera y (m)");
  render_cmd->add_option("--yaw", yaw, "camera yaw (rad)");
  render_cmd->add_flag("--noise", noise, "apply depth noise and dropout");
  CLI::App* episodes_cmd = app.add_subcommand("episodes", "generate an ObjectNav episode dataset");
  episodes_cmd->add_option("--split", split, "train, val or test");
  episodes_cmd->add_option("--houses", houses,
                           "number of houses (default: the whole split; train is large)");
  episodes_cmd->add_option("--per-house", per_house, "episodes per house");
  episodes_cmd->add_option("--out", episodes, "output JSON");
  CLI::App* run_cmd =
      app.add_subcommand("run", "step agents through episodes, record and score them");
  run_cmd->add_option("--episodes", episodes, "episode JSON")->required();
  run_cmd->add_option("--policy", policy, "oracle (privileged planner) or random");
  run_cmd->add_option("--mode", mode, "discrete or continuous");
  run_cmd->add_option("--limit", limit, "first N episodes only");
  run_cmd->add_option("--out", replay, "write the trajectories as reference_replay JSON");
  CLI::App* score_cmd =
      app.add_subcommand("score", "score recorded trajectories against their episodes");
  score_cmd->add_option("--episodes", episodes, "episode JSON")->required();
  score_cmd->add_option("--replay", replay, "reference_replay JSON")->required();
  BenchmarkRequest bench;
  bench.out_dir = "bench-out";
  // The shipped learned model is the default policy; a library built without libtorch, or a
  // tree without the model, falls back to the nearest-frontier baseline.
  const bool learned_default = policy::LearnedSelectorAvailable() &&
                               std::filesystem::is_regular_file(
                                   std::filesystem::path(policy::DefaultModelDir()) / "model.json");
  bench.selector = learned_default ? "learned" : "nearest";
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "closed-loop ObjectNav benchmark with the SDK's Navigator and WaypointFollower");
  bench_cmd->add_option("--episodes", bench.episodes_file,
                        "episode JSON (default: generate from --split / --houses)");
  bench_cmd->add_option("--split", bench.split, "train, val or test (generated episodes)");
  bench_cmd->add_option("--houses", bench.houses, "first N houses of the split (0: all)")
      ->capture_default_str();
  bench_cmd->add_option("--episodes-per-house", bench.episodes_per_house, "episodes per house")
      ->capture_default_str();
  bench_cmd->add_option("--selector", bench.selector, "random, nearest, heading or learned")
      ->capture_default_str();
  bench_cmd->add_option("--model", bench.model,
                        "learned selector's model folder (default: the shipped model)");
  CLI::Option* config_opt = bench_cmd->add_option(
      "--config", bench.config,
      "navigator YAML (default: configs/habitat_sim.yaml near the cwd or the binary, else "
      "built-in defaults)");
  bench_cmd->add_option("--limit", bench.limit, "first N episodes only (0: all)");
  bench_cmd->add_option("--seed", bench.seed, "selector, detector and noise seed")
      ->capture_default_str();
  bench_cmd
      ->add_option("--jobs", bench.jobs,
                   "worker threads (each runs one episode at a time, with its own Navigator)")
      ->capture_default_str();
  bench_cmd->add_option("--step", bench.step_seconds, "sim seconds per action")
      ->capture_default_str();
  bench_cmd->add_flag("--noise", bench.sensor_noise,
                      "sensor noise: depth noise and dropout, pose noise");
  bench_cmd
      ->add_option("--out", bench.out_dir,
                   "output folder for results.json, map PNGs and videos ('' for none)")
      ->capture_default_str();
  bench_cmd
      ->add_option("--video-episodes", bench.video_episodes,
                   "videos (RGB | BEV) of the first K episodes")
      ->capture_default_str();
  std::string log_level = "warn";
  bench_cmd
      ->add_option("--log-level", log_level, "SDK log messages to stderr: debug, info, warn, error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}))
      ->capture_default_str();
  tools::SoakRequest soak;
  CLI::App* soak_cmd = app.add_subcommand(
      "soak", "one Navigator through episode after episode, resident memory sampled");
  soak_cmd->add_option("--split", soak.split, "train, val or test")->capture_default_str();
  soak_cmd->add_option("--houses", soak.houses, "first N houses of the split")
      ->capture_default_str();
  soak_cmd->add_option("--per-house", soak.per_house, "episodes per house")->capture_default_str();
  soak_cmd->add_option("--selector", soak.selector, "random, nearest, heading or learned")
      ->capture_default_str();
  CLI::Option* soak_config = soak_cmd->add_option("--config", soak.config, "navigator YAML");
  soak_cmd->add_option("--seed", soak.seed, "selector and detector seed")->capture_default_str();
  soak_cmd->add_option("--steps", soak.steps, "actions in all")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  soak_cmd->add_option("--sample-every", soak.sample_every, "actions between memory samples")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  soak_cmd->add_option("--out", soak.out_dir, "folder for soak.csv and soak.png ('' for none)")
      ->capture_default_str();
  soak_cmd
      ->add_option("--max-growth-mb", soak.max_growth_mb,
                   "fail when the RSS maximum of the second half exceeds the first half's by "
                   "more than this (0: no check)")
      ->capture_default_str();
  tools::DemosRequest demos;
  CLI::App* demos_cmd = app.add_subcommand(
      "demos", "human-like demonstrations (reference_replay) with the SDK's pipeline in the loop");
  demos_cmd->add_option("--episodes", demos.episodes, "episode JSON (default: generate)");
  demos_cmd->add_option("--split", demos.split, "train, val or test")->capture_default_str();
  demos_cmd->add_option("--houses", demos.houses, "first N houses of the split")
      ->capture_default_str();
  demos_cmd->add_option("--per-house", demos.per_house, "episodes per house")
      ->capture_default_str();
  demos_cmd->add_option("--limit", demos.limit, "first N episodes only (0: all)");
  demos_cmd->add_option("--jobs", demos.jobs, "worker threads")->capture_default_str();
  demos_cmd->add_option("--seed", demos.seed, "demonstrator and detector seed")
      ->capture_default_str();
  CLI::Option* demos_config = demos_cmd->add_option("--config", demos.config, "navigator YAML");
  demos_cmd->add_option("--out", demos.out_dir, "output folder")->capture_default_str();
  demos_cmd->add_option("--video-episodes", demos.video_episodes, "videos of the first K")
      ->capture_default_str();
  DemonstratorOptions& dm = demos.demonstrator;
  demos_cmd->add_option("--prior-weight", dm.prior_weight, "score per object-room prior level")
      ->capture_default_str();
  demos_cmd->add_option("--distance-weight", dm.distance_weight, "score lost per metre of path")
      ->capture_default_str();
  demos_cmd->add_option("--unvisited-bonus", dm.unvisited_bonus, "frontier opens an unentered room")
      ->capture_default_str();
  demos_cmd->add_option("--commitment-bonus", dm.commitment_bonus, "near the previous choice")
      ->capture_default_str();
  demos_cmd->add_option("--temperature", dm.temperature, "softmax temperature over scores")
      ->capture_default_str();
  demos_cmd
      ->add_option("--scan-probability", dm.scan_probability,
                   "look around on first entering a promising room")
      ->capture_default_str();
  tools::LabelRequest label;
  CLI::App* label_cmd = app.add_subcommand(
      "label", "Frontier-based Human-Intent Labeling of demonstrations into a corpus shard");
  label_cmd->add_option("--episodes", label.episodes, "episode JSON")->required();
  label_cmd->add_option("--demos", label.demos, "reference_replay JSON")->required();
  label_cmd->add_option("--out", label.out_dir, "corpus folder")->capture_default_str();
  label_cmd->add_option("--shard", label.shard, "i/N: label demonstrations i, i+N, ...")
      ->capture_default_str();
  label_cmd->add_option("--jobs", label.jobs, "worker threads")->capture_default_str();
  label_cmd->add_option("--every", label.every, "sample every N replay steps")
      ->capture_default_str();
  label_cmd->add_option("--limit", label.limit, "first N demonstrations of the shard (0: all)");
  label_cmd->add_flag("--chat", label.chat,
                      "also write full-size images and InternVL-style chat.jsonl (for a VLM)");
  CLI::Option* label_config = label_cmd->add_option("--config", label.config, "navigator YAML");
  CLI11_PARSE(app, argc, argv);
  if (*demos_cmd) {
    if (demos_config->count() == 0) demos.config = FindDefaultConfig(argv[0]);
    return tools::DemosCommand(demos);
  }
  if (*label_cmd) {
    if (label_config->count() == 0) label.config = FindDefaultConfig(argv[0]);
    return tools::LabelCommand(label);
  }

  if (*house_cmd) return HouseCommand(seed, out, mpp);
  if (*render_cmd) return RenderCommand(seed, prefix, x, y, yaw, noise);
  if (*episodes_cmd) return EpisodesCommand(split, houses, per_house, episodes);
  if (*run_cmd) return RunCommand(episodes, policy, mode, limit, replay);
  if (*score_cmd) return ScoreCommand(episodes, replay);
  if (*soak_cmd) {
    if (soak_config->count() == 0) soak.config = FindDefaultConfig(argv[0]);
    return tools::SoakCommand(soak);
  }
  if (*bench_cmd) {
    if (config_opt->count() == 0) bench.config = FindDefaultConfig(argv[0]);
    const std::map<std::string, LogLevel> levels = {{"debug", LogLevel::kDebug},
                                                    {"info", LogLevel::kInfo},
                                                    {"warn", LogLevel::kWarn},
                                                    {"error", LogLevel::kError}};
    SetLogSink(nullptr, levels.at(log_level));  // null sink: stderr
    return BenchCommand(bench);
  }
  return 1;
}
