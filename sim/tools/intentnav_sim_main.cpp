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
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "intentnav/core/log.h"
#include "intentnav/policy/selector.h"
#include "intentnav/policy/selector_module.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/training/demonstrator.h"

namespace {

using namespace intentnav;
using namespace intentnav::sim;

using tools::FindDefaultConfig;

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
  // The shipped learned model is the default policy; without the learned module (a build
  // without libtorch, an install without intentnav-learned) or the model, the
  // nearest-frontier baseline. Found, not loaded: other subcommands never map libtorch.
  const bool learned_default = policy::FindSelectorModule("learned", nullptr).ok() &&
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
  bench_cmd
      ->add_option("--selector", bench.selector,
                   "random, nearest, heading, learned or vlm (a VLM server, see --endpoint)")
      ->capture_default_str();
  bench_cmd->add_option("--endpoint", bench.endpoint,
                        "VLM server base URL for --selector vlm, e.g. http://127.0.0.1:8000/v1");
  bench_cmd->add_option("--module-option", bench.module_options,
                        "KEY=VALUE of the selector module's section, e.g. timeout_ms=8000 "
                        "(repeatable)");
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

  if (*house_cmd) return tools::HouseCommand(seed, out, mpp);
  if (*render_cmd) return tools::RenderCommand(seed, prefix, x, y, yaw, noise);
  if (*episodes_cmd) return tools::EpisodesCommand(split, houses, per_house, episodes);
  if (*run_cmd) return tools::RunCommand(episodes, policy, mode, limit, replay);
  if (*score_cmd) return tools::ScoreCommand(episodes, replay);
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
    return tools::BenchCommand(bench);
  }
  return 1;
}
