// The training corpus written by the labeling tool (format "intentnav-corpus/1", read by
// training/intentnav_training/corpus.py). One shard is a folder:
//   shard.json     format, input sizes, sample and image counts, category and room-type
//                  vocabularies
//   samples.jsonl  one sample per line: goal, agent pose, candidates (type, world, BEV pixel,
//                  eq. 4 feature, path length, distance to the trajectory, world bearing, ego
//                  image row, the simulator's room type), labels of strategies 0/1/2
//   bev.u8         samples x bev x bev x 3 bytes: the policy's BEV render, area-resized
//   ego.u8         images x ego x ego x 3 bytes: candidate memory frames, one row per frame
// Both .u8 files use the selector's own preprocessing (policy/learned_inputs.h). Optionally,
// for fine-tuning a real VLM on a GPU, full-size images (bev/*.png, ego/*.jpg) and
// chat.jsonl: InternVL-style conversations with the appendix G prompt and the <id_k> answer.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/policy/learned_inputs.h"
#include "intentnav/sim/training/intent_labeling.h"

namespace intentnav::sim {

// The goal vocabulary of corpora and models: the 21 MP3D ObjectNav categories in the order of
// objectnav-conventions.md (the HM3D 6 are among them).
const std::vector<std::string>& CorpusCategories();

struct CorpusWriterOptions {
  policy::LearnedInputSizes sizes;
  bool full_images = false;  // bev/*.png and ego/*.jpg next to the .u8 files
  bool chat = false;         // chat.jsonl (implies full_images)
  int chat_strategy = 2;     // the label the chat answers carry
};

struct CorpusStats {
  int32_t episodes = 0, kept = 0;
  std::map<std::string, int32_t> dropped;  // reason -> count
  int64_t samples = 0, target_samples = 0, fallbacks = 0, images = 0;
  int64_t candidates = 0;  // summed over samples
  int32_t max_candidates = 0;
  int64_t agree_01 = 0, agree_02 = 0, agree_12 = 0;  // frontier steps where labels agree
  // Demonstrations that record their intent: frontier steps with an intent label, and how
  // many of them each strategy's label equals (LabeledSample::intent_label).
  int64_t intent_steps = 0, intent_agree_0 = 0, intent_agree_1 = 0, intent_agree_2 = 0;
  std::map<std::string, int64_t> samples_per_goal;
};

class CorpusWriter {
 public:
  // Creates `dir` (and the image folders when asked). kIo when it cannot.
  Status Open(const std::string& dir, const CorpusWriterOptions& options);
  // Appends one labelled episode (a dropped one only counts in the statistics).
  Status Add(const LabeledEpisode& episode);
  // Writes shard.json and stats.json; the shard is complete after this.
  Status Close();
  const CorpusStats& stats() const { return stats_; }

 private:
  std::string dir_;
  CorpusWriterOptions options_;
  std::ofstream samples_, bev_, ego_, chat_;
  std::map<uint64_t, int64_t> image_rows_;  // memory frame id -> ego.u8 row (this episode)
  CorpusStats stats_;
  bool open_ = false;
};

// stats.json of several shards summed (for the corpus table).
Status MergeCorpusStats(const std::vector<std::string>& shard_dirs, CorpusStats* out);
Status WriteCorpusStats(const std::string& path, const CorpusStats& stats);

}  // namespace intentnav::sim
