#include "intentnav/sim/training/training_corpus.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "intentnav/sim/world/house.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::sim {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

std::string Numbered(const char* folder, int64_t n, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s/%06lld.%s", folder, static_cast<long long>(n), ext);
  return buf;
}

Status WriteRgb(const std::string& path, const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(path, bgr)) return Status(StatusCode::kIo, "cannot write " + path);
  return Status::Ok();
}

}  // namespace

// stats.json is the struct itself: one declaration serves the writer and the reader.
// Fields missing from an older stats.json read as their defaults.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CorpusStats, episodes, kept, dropped, samples,
                                                target_samples, fallbacks, images, candidates,
                                                max_candidates, agree_01, agree_02, agree_12,
                                                intent_steps, intent_agree_0, intent_agree_1,
                                                intent_agree_2, samples_per_goal)

const std::vector<std::string>& CorpusCategories() {
  static const std::vector<std::string> kCategories = target::ObjectNavCategoryNames();
  return kCategories;
}

Status CorpusWriter::Open(const std::string& dir, const CorpusWriterOptions& options) {
  if (open_) return Status(StatusCode::kInvalidArgument, "corpus writer is already open");
  if (options.chat_strategy < 0 || options.chat_strategy >= kNumLabelStrategies)
    return Status(StatusCode::kInvalidArgument, "chat_strategy must be 0, 1 or 2");
  options_ = options;
  if (options_.chat) options_.full_images = true;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (options_.full_images) {
    fs::create_directories(fs::path(dir) / "bev", ec);
    fs::create_directories(fs::path(dir) / "ego", ec);
  }
  if (ec || !fs::is_directory(dir)) return Status(StatusCode::kIo, "cannot create " + dir);
  dir_ = dir;
  samples_.open(fs::path(dir) / "samples.jsonl", std::ios::trunc);
  bev_.open(fs::path(dir) / "bev.u8", std::ios::binary | std::ios::trunc);
  ego_.open(fs::path(dir) / "ego.u8", std::ios::binary | std::ios::trunc);
  if (options_.chat) chat_.open(fs::path(dir) / "chat.jsonl", std::ios::trunc);
  if (!samples_ || !bev_ || !ego_ || (options_.chat && !chat_))
    return Status(StatusCode::kIo, "cannot open the shard files in " + dir);
  stats_ = CorpusStats{};
  image_rows_.clear();
  open_ = true;
  return Status::Ok();
}

Status CorpusWriter::Add(const LabeledEpisode& e) {
  if (!open_) return Status(StatusCode::kNotReady, "corpus writer is not open");
  ++stats_.episodes;
  if (!e.dropped.empty()) {
    ++stats_.dropped[e.dropped.rfind("replay state mismatch", 0) == 0 ? "replay state mismatch"
                                                                      : e.dropped];
    return Status::Ok();
  }
  ++stats_.kept;
  // Frame ids are unique within one navigator's lifetime only (one episode): rows are mapped
  // per episode. Frames first, so every sample can name its image rows.
  image_rows_.clear();
  for (const auto& [id, rgb] : e.images) {
    if (image_rows_.count(id)) continue;
    cv::Mat small;
    INTENTNAV_RETURN_IF_ERROR(policy::PrepareEgoInput(rgb, options_.sizes.ego, &small));
    ego_.write(reinterpret_cast<const char*>(small.data),
               static_cast<std::streamsize>(small.total() * small.elemSize()));
    const int64_t row = stats_.images++;
    image_rows_[id] = row;
    if (options_.full_images)
      INTENTNAV_RETURN_IF_ERROR(
          WriteRgb((fs::path(dir_) / Numbered("ego", row, "jpg")).string(), rgb));
  }
  for (const LabeledSample& s : e.samples) {
    const int64_t k = stats_.samples++;
    cv::Mat bev;
    INTENTNAV_RETURN_IF_ERROR(policy::PrepareBevInput(s.bev, options_.sizes.bev, &bev));
    bev_.write(reinterpret_cast<const char*>(bev.data),
               static_cast<std::streamsize>(bev.total() * bev.elemSize()));
    json j;
    j["sample"] = k;
    j["episode_id"] = s.episode_id;
    j["step"] = s.step;
    j["goal"] = s.goal;
    j["agent"] = {s.agent.x(), s.agent.y()};
    j["yaw"] = s.yaw;
    j["bev"] = k;
    std::vector<std::string> chat_images;
    if (options_.full_images) {
      const std::string png = Numbered("bev", k, "png");
      INTENTNAV_RETURN_IF_ERROR(WriteRgb((fs::path(dir_) / png).string(), s.bev));
      j["bev_png"] = png;
      chat_images.push_back(png);
    }
    json cands = json::array();
    for (std::size_t c = 0; c < s.candidates.size(); ++c) {
      const candidates::Candidate& cd = s.candidates[c];
      json jc;
      jc["type"] = cd.type == policy::CandidateType::kTarget ? "target" : "frontier";
      jc["world"] = {cd.world.x(), cd.world.y()};
      jc["pixel"] = {cd.pixel.row, cd.pixel.col};
      jc["feature"] = {cd.feature[0], cd.feature[1], cd.feature[2]};
      // Path length on the agent's own map (what the navigator's planner would drive); null
      // when unknown (a target the current map cannot reach).
      if (std::isfinite(cd.geodesic))
        jc["geodesic"] = cd.geodesic;
      else
        jc["geodesic"] = nullptr;
      // Distance to the agent's own trajectory (candidates::Candidate::trajectory_distance).
      if (std::isfinite(cd.trajectory_distance))
        jc["trajectory_distance"] = cd.trajectory_distance;
      else
        jc["trajectory_distance"] = nullptr;
      // The simulator's room type at the candidate (LabeledSample::rooms); null outside rooms.
      const int32_t room = c < s.rooms.size() ? s.rooms[c] : -1;
      if (room >= 0)
        jc["room"] = RoomTypeName(static_cast<RoomType>(room));
      else
        jc["room"] = nullptr;
      const Eigen::Vector2d d = cd.world - s.agent;
      jc["bearing"] = std::atan2(d.y(), d.x());
      const uint64_t id = c < s.image_ids.size() ? s.image_ids[c] : 0;
      const auto it = image_rows_.find(id);
      jc["image"] = it == image_rows_.end() ? int64_t{-1} : it->second;
      if (options_.full_images && it != image_rows_.end()) {
        jc["image_file"] = Numbered("ego", it->second, "jpg");
        chat_images.push_back(Numbered("ego", it->second, "jpg"));
      } else {
        jc["image_file"] = nullptr;
      }
      cands.push_back(std::move(jc));
    }
    j["candidates"] = std::move(cands);
    j["labels"] = {{"0", s.labels[0]}, {"1", s.labels[1]}, {"2", s.labels[2]}};
    j["target_step"] = s.target_step;
    if (s.intent_label >= 0)
      j["intent_label"] = s.intent_label;
    else
      j["intent_label"] = nullptr;
    j["fallback"] = s.fallback;
    samples_ << j.dump() << '\n';
    if (options_.chat) {
      json chat;
      chat["id"] = s.episode_id + "/" + std::to_string(s.step);
      chat["image"] = chat_images;
      chat["conversations"] = {
          {{"from", "human"}, {"value", s.prompt}},
          {{"from", "gpt"},
           {"value", "<id_" + std::to_string(s.labels[options_.chat_strategy]) + ">"}}};
      chat_ << chat.dump() << '\n';
    }
    stats_.candidates += static_cast<int64_t>(s.candidates.size());
    stats_.max_candidates =
        std::max(stats_.max_candidates, static_cast<int32_t>(s.candidates.size()));
    ++stats_.samples_per_goal[s.goal];
    if (s.target_step) {
      ++stats_.target_samples;
    } else {
      stats_.fallbacks += s.fallback ? 1 : 0;
      stats_.agree_01 += s.labels[0] == s.labels[1] ? 1 : 0;
      stats_.agree_02 += s.labels[0] == s.labels[2] ? 1 : 0;
      stats_.agree_12 += s.labels[1] == s.labels[2] ? 1 : 0;
      if (s.intent_label >= 0) {
        ++stats_.intent_steps;
        stats_.intent_agree_0 += s.labels[0] == s.intent_label ? 1 : 0;
        stats_.intent_agree_1 += s.labels[1] == s.intent_label ? 1 : 0;
        stats_.intent_agree_2 += s.labels[2] == s.intent_label ? 1 : 0;
      }
    }
  }
  if (!samples_ || !bev_ || !ego_) return Status(StatusCode::kIo, "write failed in " + dir_);
  return Status::Ok();
}

Status CorpusWriter::Close() {
  if (!open_) return Status(StatusCode::kNotReady, "corpus writer is not open");
  samples_.close();
  bev_.close();
  ego_.close();
  if (chat_.is_open()) chat_.close();
  open_ = false;
  json shard;
  shard["format"] = "intentnav-corpus/1";
  shard["bev_size"] = options_.sizes.bev;
  shard["ego_size"] = options_.sizes.ego;
  shard["samples"] = stats_.samples;
  shard["images"] = stats_.images;
  shard["categories"] = CorpusCategories();
  std::vector<std::string> room_types;
  for (int32_t r = 0; r < kNumRoomTypes; ++r)
    room_types.push_back(RoomTypeName(static_cast<RoomType>(r)));
  shard["room_types"] = room_types;  // the vocabulary of the candidates' "room"
  std::ofstream f(fs::path(dir_) / "shard.json", std::ios::trunc);
  f << shard.dump(2) << '\n';
  if (!f) return Status(StatusCode::kIo, "cannot write shard.json in " + dir_);
  return WriteCorpusStats((fs::path(dir_) / "stats.json").string(), stats_);
}

Status WriteCorpusStats(const std::string& path, const CorpusStats& s) {
  std::ofstream f(path, std::ios::trunc);
  f << json(s).dump(2) << '\n';
  if (!f) return Status(StatusCode::kIo, "cannot write " + path);
  return Status::Ok();
}

Status MergeCorpusStats(const std::vector<std::string>& dirs, CorpusStats* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "stats output is NULL");
  CorpusStats m;
  for (const std::string& d : dirs) {
    std::ifstream f(fs::path(d) / "stats.json");
    if (!f) return Status(StatusCode::kIo, "cannot read " + d + "/stats.json");
    try {
      const CorpusStats one = json::parse(f).get<CorpusStats>();
      m.episodes += one.episodes;
      m.kept += one.kept;
      for (const auto& [k, v] : one.dropped) m.dropped[k] += v;
      m.samples += one.samples;
      m.target_samples += one.target_samples;
      m.fallbacks += one.fallbacks;
      m.images += one.images;
      m.candidates += one.candidates;
      m.max_candidates = std::max(m.max_candidates, one.max_candidates);
      m.agree_01 += one.agree_01;
      m.agree_02 += one.agree_02;
      m.agree_12 += one.agree_12;
      m.intent_steps += one.intent_steps;
      m.intent_agree_0 += one.intent_agree_0;
      m.intent_agree_1 += one.intent_agree_1;
      m.intent_agree_2 += one.intent_agree_2;
      for (const auto& [k, v] : one.samples_per_goal) m.samples_per_goal[k] += v;
    } catch (const std::exception& ex) {
      return Status(StatusCode::kConfigParse, d + "/stats.json: " + ex.what());
    }
  }
  *out = std::move(m);
  return Status::Ok();
}

}  // namespace intentnav::sim
