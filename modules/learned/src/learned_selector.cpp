#include "intentnav/learned/learned_selector.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <list>
#include <mutex>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <torch/script.h>
#include <nlohmann/json.hpp>

#include "intentnav/policy/learned_inputs.h"

namespace intentnav::policy {
namespace {

constexpr const char* kFormat = "intentnav-selector/1";

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool IsDir(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string Join(const std::string& dir, const char* file) {
  if (!dir.empty() && dir.back() == '/') return dir + file;
  return dir + "/" + file;
}

// First line of a c10::Error (the rest is a C++/TorchScript backtrace).
std::string Brief(const std::exception& e) {
  std::string s = e.what();
  const std::size_t nl = s.find('\n');
  if (nl != std::string::npos) s.resize(nl);
  return s;
}

// A copy of an image in a uint8 [rows, cols, 3] tensor (rgb: continuous CV_8UC3).
void CopyImage(const cv::Mat& rgb, uint8_t* dst) {
  std::memcpy(dst, rgb.data, rgb.total() * rgb.elemSize());
}

struct ModelInfo {
  int bev_size = 64;
  int ego_size = 32;
  int embed_dim = 0;
  int max_candidates = kMaxCandidateIds;
  // 2: frontier / target; 3: a followed frontier is type 2 (SelectorCandidate::followed).
  int candidate_types = 2;
  // 3: eq. 4 (d_norm, sin, cos); 4: plus PathFeature; 5: plus VisitFeature (learned_inputs.h).
  int geometry_features = 3;
  std::vector<std::string> categories;
};

Status Invalid(const std::string& path, const std::string& what) {
  return Status(StatusCode::kConfigInvalidValue, path + ": " + what);
}

Status ReadIntField(const nlohmann::json& j, const std::string& path, const char* key, int lo,
                    int hi, int* out) {
  if (!j.contains(key)) return Invalid(path, std::string("missing \"") + key + "\"");
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer())
    return Invalid(path, std::string("\"") + key + "\" is not an integer");
  const int64_t x = v.get<int64_t>();
  if (x < lo || x > hi) {
    return Invalid(path, std::string("\"") + key + "\" must be in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
  }
  *out = static_cast<int>(x);
  return Status::Ok();
}

Status ReadModelJson(const std::string& path, ModelInfo* info) {
  std::ifstream in(path);
  if (!in) return Status(StatusCode::kIo, "cannot read " + path);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Invalid(path, "not valid JSON");
  if (!j.is_object()) return Invalid(path, "not a JSON object");
  if (!j.contains("format") || !j.at("format").is_string() ||
      j.at("format").get<std::string>() != kFormat) {
    return Invalid(path, std::string("\"format\" must be \"") + kFormat + "\"");
  }
  INTENTNAV_RETURN_IF_ERROR(ReadIntField(j, path, "bev_size", 4, 1024, &info->bev_size));
  INTENTNAV_RETURN_IF_ERROR(ReadIntField(j, path, "ego_size", 4, 1024, &info->ego_size));
  INTENTNAV_RETURN_IF_ERROR(ReadIntField(j, path, "embed_dim", 1, 65536, &info->embed_dim));
  INTENTNAV_RETURN_IF_ERROR(
      ReadIntField(j, path, "max_candidates", 1, kMaxCandidateIds, &info->max_candidates));
  if (j.contains("candidate_types")) {  // optional: models before it have two
    INTENTNAV_RETURN_IF_ERROR(
        ReadIntField(j, path, "candidate_types", 2, 3, &info->candidate_types));
  }
  if (j.contains("geometry_features")) {  // optional: models before it have three
    INTENTNAV_RETURN_IF_ERROR(
        ReadIntField(j, path, "geometry_features", 3, 5, &info->geometry_features));
  }
  if (!j.contains("categories") || !j.at("categories").is_array() || j.at("categories").empty()) {
    return Invalid(path, "\"categories\" must be a non-empty list of names");
  }
  std::unordered_set<std::string> seen;
  for (const nlohmann::json& c : j.at("categories")) {
    if (!c.is_string() || c.get<std::string>().empty()) {
      return Invalid(path, "\"categories\" must hold non-empty strings");
    }
    if (!seen.insert(c.get<std::string>()).second) {
      return Invalid(path, "category \"" + c.get<std::string>() + "\" is listed twice");
    }
    info->categories.push_back(c.get<std::string>());
  }
  return Status::Ok();
}

}  // namespace

struct LearnedSelector::Impl {
  std::string dir;
  LearnedSelectorOptions options;
  ModelInfo info;
  torch::jit::Module encoder;
  torch::jit::Module head;

  std::mutex run_mutex;  // one Select at a time (the modules, the scratch below)

  // LRU cache of frame embeddings; most recent at the front. Guarded by cache_mutex (read by
  // NeedsImage on the ingest thread).
  struct Entry {
    std::list<uint64_t>::iterator lru;
    std::vector<float> embedding;
  };
  mutable std::mutex cache_mutex;
  std::list<uint64_t> lru;
  std::unordered_map<uint64_t, Entry> cache;
  LearnedSelectorCounters counters;

  // Caller holds cache_mutex.
  void Insert(uint64_t id, std::vector<float> embedding) {
    if (options.cache_entries == 0) return;
    auto it = cache.find(id);
    if (it != cache.end()) {
      lru.splice(lru.begin(), lru, it->second.lru);
      it->second.embedding = std::move(embedding);
      return;
    }
    while (cache.size() >= options.cache_entries && !lru.empty()) {
      cache.erase(lru.back());
      lru.pop_back();
    }
    lru.push_front(id);
    cache.emplace(id, Entry{lru.begin(), std::move(embedding)});
  }

  // Runs ego_encoder on `images` (uint8 [M, S, S, 3]) into M rows of embed_dim floats.
  Status Encode(const torch::Tensor& images, std::vector<std::vector<float>>* rows) {
    const int64_t m = images.size(0);
    torch::Tensor out = encoder.forward({images}).toTensor();
    if (out.dim() != 2 || out.size(0) != m || out.size(1) != info.embed_dim) {
      return Status(StatusCode::kSelectorFailed, "ego_encoder returned shape " +
                                                     std::string(c10::str(out.sizes())) +
                                                     ", expected [" + std::to_string(m) + ", " +
                                                     std::to_string(info.embed_dim) + "]");
    }
    out = out.to(torch::kFloat32).contiguous();
    const float* p = out.data_ptr<float>();
    rows->assign(static_cast<std::size_t>(m), {});
    for (int64_t i = 0; i < m; ++i) {
      const float* r = p + i * info.embed_dim;
      for (int k = 0; k < info.embed_dim; ++k) {
        if (!std::isfinite(r[k])) {
          return Status(StatusCode::kSelectorFailed, "ego_encoder returned a non-finite embedding");
        }
      }
      (*rows)[static_cast<std::size_t>(i)].assign(r, r + info.embed_dim);
    }
    return Status::Ok();
  }

  // Runs selector_head; `logits` gets n finite values.
  Status Head(const torch::Tensor& bev, int64_t goal, double yaw, const torch::Tensor& ego,
              const torch::Tensor& has_image, const torch::Tensor& geometry,
              const torch::Tensor& ctype, std::vector<double>* logits) {
    const int64_t n = ego.size(1);
    torch::Tensor goal_t = torch::full({1}, goal, torch::kInt64);
    torch::Tensor state = torch::empty({1, 2}, torch::kFloat32);
    state[0][0] = static_cast<float>(std::sin(yaw));
    state[0][1] = static_cast<float>(std::cos(yaw));
    torch::Tensor out =
        head.forward({bev, goal_t, state, ego, has_image, geometry, ctype}).toTensor();
    if (out.numel() != n || (out.dim() == 2 && out.size(0) != 1) || out.dim() > 2) {
      return Status(StatusCode::kSelectorFailed, "selector_head returned shape " +
                                                     std::string(c10::str(out.sizes())) +
                                                     ", expected [1, " + std::to_string(n) + "]");
    }
    out = out.reshape({n}).to(torch::kFloat64).contiguous();
    const double* p = out.data_ptr<double>();
    logits->assign(p, p + n);
    for (double v : *logits) {
      if (!std::isfinite(v)) {
        return Status(StatusCode::kSelectorFailed, "selector_head returned a non-finite logit");
      }
    }
    return Status::Ok();
  }

  // The ego embeddings of one decision: the head's ego / has_image inputs, the frames to
  // encode, and what to commit to the cache and counters once the decision succeeds.
  struct EgoInputs {
    torch::Tensor ego, has_image;  // float32 [1, n, embed_dim], [1, n]
    LearnedSelectorCounters delta;
    std::vector<std::size_t> to_encode;    // candidate index of each distinct image to encode
    std::vector<std::size_t> encode_row;   // per candidate: row in the batch, or SIZE_MAX
    std::vector<uint64_t> hits;            // cached frames used (made most recent on success)
    std::vector<std::vector<float>> rows;  // the encoder's output, one row per to_encode
  };

  Status SelectLocked(const SelectorInput& in, std::vector<double>* probabilities);
  // The stages of SelectLocked, in order.
  Status CheckInput(const SelectorInput& in, int64_t* goal) const;
  void LookUpEmbeddings(const SelectorInput& in, EgoInputs* ego);
  Status EncodeMissing(const SelectorInput& in, EgoInputs* ego);
  void GeometryInputs(const SelectorInput& in, torch::Tensor* geometry, torch::Tensor* ctype) const;
  std::vector<double> Probabilities(const std::vector<double>& logits) const;
  void Commit(const SelectorInput& in, EgoInputs* ego);
};

LearnedSelector::LearnedSelector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LearnedSelector::~LearnedSelector() = default;

Status LearnedSelector::Load(const std::string& model_dir, const LearnedSelectorOptions& options,
                             std::unique_ptr<LearnedSelector>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "selector output is NULL");
  if (options.threads < 0 || options.threads > 256) {
    return Status(StatusCode::kInvalidArgument, "learned selector threads must be in [0, 256]");
  }
  if (options.cache_entries > (std::size_t{1} << 24)) {
    return Status(StatusCode::kInvalidArgument,
                  "learned selector cache_entries must be at most 16777216");
  }
  if (model_dir.empty()) return Status(StatusCode::kIo, "learned selector: no model directory");
  if (!IsDir(model_dir)) {
    return Status(StatusCode::kIo, "learned selector: model directory " + model_dir +
                                       " does not exist (selection.model, INTENTNAV_MODEL_DIR)");
  }
  const std::string json_path = Join(model_dir, "model.json");
  const std::string encoder_path = Join(model_dir, "ego_encoder.pt");
  const std::string head_path = Join(model_dir, "selector_head.pt");
  for (const std::string& p : {json_path, encoder_path, head_path}) {
    if (!IsFile(p)) return Status(StatusCode::kIo, "learned selector: missing " + p);
  }
  auto impl = std::make_unique<Impl>();
  impl->dir = model_dir;
  impl->options = options;
  try {
    INTENTNAV_RETURN_IF_ERROR(ReadModelJson(json_path, &impl->info));
  } catch (const std::exception& e) {
    return Invalid(json_path, Brief(e));
  }
  if (options.threads > 0) {
    try {
      at::set_num_threads(options.threads);
    } catch (const std::exception& e) {
      return Status(StatusCode::kInternal, "cannot set libtorch threads: " + Brief(e));
    }
  }
  for (const auto& [path, module] :
       {std::make_pair(&encoder_path, &impl->encoder), std::make_pair(&head_path, &impl->head)}) {
    try {
      *module = torch::jit::load(*path, torch::kCPU);
      module->eval();
    } catch (const std::exception& e) {
      return Status(StatusCode::kIo, "cannot load TorchScript " + *path + ": " + Brief(e));
    }
  }
  // One dry run of each module, so a model that disagrees with model.json fails here.
  try {
    c10::InferenceMode guard;
    const ModelInfo& mi = impl->info;
    std::vector<std::vector<float>> rows;
    Status s = impl->Encode(torch::zeros({1, mi.ego_size, mi.ego_size, 3}, torch::kUInt8), &rows);
    if (!s.ok()) return Status(StatusCode::kConfigInvalidValue, encoder_path + ": " + s.message());
    std::vector<double> logits;
    s = impl->Head(torch::zeros({1, mi.bev_size, mi.bev_size, 3}, torch::kUInt8), 0, 0.0,
                   torch::zeros({1, 1, mi.embed_dim}, torch::kFloat32),
                   torch::zeros({1, 1}, torch::kFloat32),
                   torch::zeros({1, 1, mi.geometry_features}, torch::kFloat32),
                   torch::zeros({1, 1}, torch::kInt64), &logits);
    if (!s.ok()) return Status(StatusCode::kConfigInvalidValue, head_path + ": " + s.message());
  } catch (const std::exception& e) {
    return Status(StatusCode::kIo,
                  "the TorchScript model in " + model_dir + " does not run: " + Brief(e));
  }
  out->reset(new LearnedSelector(std::move(impl)));
  return Status::Ok();
}

bool LearnedSelector::NeedsImage(uint64_t image_id) const {
  if (image_id == 0) return false;
  std::lock_guard<std::mutex> lock(impl_->cache_mutex);
  return impl_->cache.find(image_id) == impl_->cache.end();
}

Status LearnedSelector::Select(const SelectorInput& in, std::vector<double>* probabilities) {
  if (probabilities == nullptr) return Status(StatusCode::kNullArgument, "probabilities is NULL");
  std::lock_guard<std::mutex> lock(impl_->run_mutex);
  try {
    return impl_->SelectLocked(in, probabilities);
  } catch (const std::bad_alloc&) {
    return Status(StatusCode::kOutOfMemory, "learned selector: out of memory");
  } catch (const std::exception& e) {
    return Status(StatusCode::kSelectorFailed, "learned selector: " + Brief(e));
  } catch (...) {
    return Status(StatusCode::kSelectorFailed, "learned selector: unknown exception");
  }
}

Status LearnedSelector::Impl::SelectLocked(const SelectorInput& in,
                                           std::vector<double>* probabilities) {
  int64_t goal = 0;
  INTENTNAV_RETURN_IF_ERROR(CheckInput(in, &goal));
  cv::Mat bev_small;
  INTENTNAV_RETURN_IF_ERROR(PrepareBevInput(in.bev, info.bev_size, &bev_small));
  EgoInputs ego;
  LookUpEmbeddings(in, &ego);
  INTENTNAV_RETURN_IF_ERROR(EncodeMissing(in, &ego));
  torch::Tensor geometry, ctype;
  GeometryInputs(in, &geometry, &ctype);
  torch::Tensor bev = torch::empty({1, info.bev_size, info.bev_size, 3}, torch::kUInt8);
  CopyImage(bev_small, bev.data_ptr<uint8_t>());
  std::vector<double> logits;
  {
    c10::InferenceMode guard;
    INTENTNAV_RETURN_IF_ERROR(
        Head(bev, goal, in.agent_yaw, ego.ego, ego.has_image, geometry, ctype, &logits));
  }
  std::vector<double> p = Probabilities(logits);
  Commit(in, &ego);
  *probabilities = std::move(p);
  return Status::Ok();
}

// What the model cannot take is an input error, before any work: too many candidates,
// image lists of the wrong length, a goal outside the model's categories, no BEV. goal gets
// the goal's index in the categories.
Status LearnedSelector::Impl::CheckInput(const SelectorInput& in, int64_t* goal) const {
  INTENTNAV_RETURN_IF_ERROR(ValidateSelectorInput(in));
  const std::size_t n = in.candidates.size();
  if (n > static_cast<std::size_t>(info.max_candidates)) {
    return Status(StatusCode::kInvalidArgument, "the model takes at most " +
                                                    std::to_string(info.max_candidates) +
                                                    " candidates, got " + std::to_string(n));
  }
  if (!in.images.empty() && in.images.size() != n) {
    return Status(StatusCode::kInvalidArgument, "images must be empty or one per candidate");
  }
  if (!in.image_ids.empty() && in.image_ids.size() != n) {
    return Status(StatusCode::kInvalidArgument, "image_ids must be empty or one per candidate");
  }
  const auto goal_it = std::find(info.categories.begin(), info.categories.end(), in.goal);
  if (goal_it == info.categories.end()) {
    return Status(StatusCode::kUnknownCategory,
                  "goal '" + in.goal + "' is not a category of the model in " + dir);
  }
  *goal = goal_it - info.categories.begin();
  if (in.bev.empty()) {
    return Status(StatusCode::kInvalidArgument, "the learned selector needs the BEV render");
  }
  return Status::Ok();
}

// Cached frames skip the encoder: hits are copied into the ego rows now (a later insertion
// may evict them); the distinct uncached frames with an image are queued for one batch.
void LearnedSelector::Impl::LookUpEmbeddings(const SelectorInput& in, EgoInputs* ego) {
  const std::size_t n = in.candidates.size();
  const int e = info.embed_dim;
  ego->ego = torch::zeros({1, static_cast<int64_t>(n), e}, torch::kFloat32);
  ego->has_image = torch::zeros({1, static_cast<int64_t>(n)}, torch::kFloat32);
  float* ego_p = ego->ego.data_ptr<float>();
  float* has_p = ego->has_image.data_ptr<float>();
  ego->encode_row.assign(n, SIZE_MAX);
  std::unordered_map<uint64_t, std::size_t> batch_of_id;
  std::lock_guard<std::mutex> lock(cache_mutex);
  for (std::size_t i = 0; i < n; ++i) {
    const uint64_t id = in.image_ids.empty() ? 0 : in.image_ids[i];
    const bool has_mat = !in.images.empty() && !in.images[i].empty();
    if (id != 0) {
      auto it = cache.find(id);
      if (it != cache.end()) {
        std::copy(it->second.embedding.begin(), it->second.embedding.end(), ego_p + i * e);
        has_p[i] = 1.0f;
        ++ego->delta.cache_hits;
        ego->hits.push_back(id);
        continue;
      }
      ++ego->delta.cache_misses;
      auto b = batch_of_id.find(id);
      if (b != batch_of_id.end()) {  // a frame shared by two candidates: encoded once
        ego->encode_row[i] = b->second;
        continue;
      }
      if (!has_mat) {
        ++ego->delta.missing_images;
        continue;
      }
      batch_of_id.emplace(id, ego->to_encode.size());
    } else if (!has_mat) {
      continue;  // no memory frame
    }
    ego->encode_row[i] = ego->to_encode.size();
    ego->to_encode.push_back(i);
  }
}

// The queued frames go through ego_encoder in one batched call; every candidate that shares
// a queued frame gets its row.
Status LearnedSelector::Impl::EncodeMissing(const SelectorInput& in, EgoInputs* ego) {
  if (ego->to_encode.empty()) return Status::Ok();
  const std::size_t n = in.candidates.size();
  const int e = info.embed_dim;
  const int s = info.ego_size;
  torch::Tensor batch =
      torch::empty({static_cast<int64_t>(ego->to_encode.size()), s, s, 3}, torch::kUInt8);
  uint8_t* bp = batch.data_ptr<uint8_t>();
  for (std::size_t r = 0; r < ego->to_encode.size(); ++r) {
    cv::Mat small;
    INTENTNAV_RETURN_IF_ERROR(PrepareEgoInput(in.images[ego->to_encode[r]], s, &small));
    CopyImage(small, bp + r * static_cast<std::size_t>(s * s * 3));
  }
  c10::InferenceMode guard;
  INTENTNAV_RETURN_IF_ERROR(Encode(batch, &ego->rows));
  ego->delta.encodes = ego->to_encode.size();
  ego->delta.encoder_calls = 1;
  float* ego_p = ego->ego.data_ptr<float>();
  float* has_p = ego->has_image.data_ptr<float>();
  for (std::size_t i = 0; i < n; ++i) {
    if (ego->encode_row[i] == SIZE_MAX) continue;
    const std::vector<float>& row = ego->rows[ego->encode_row[i]];
    std::copy(row.begin(), row.end(), ego_p + i * e);
    has_p[i] = 1.0f;
  }
  return Status::Ok();
}

// The head's per-candidate inputs in the model's layout: geometry (eq. 4, then PathFeature
// and VisitFeature as the model asks) and the candidate type.
void LearnedSelector::Impl::GeometryInputs(const SelectorInput& in, torch::Tensor* geometry,
                                           torch::Tensor* ctype) const {
  const std::size_t n = in.candidates.size();
  const int gf = info.geometry_features;
  *geometry = torch::empty({1, static_cast<int64_t>(n), gf}, torch::kFloat32);
  *ctype = torch::empty({1, static_cast<int64_t>(n)}, torch::kInt64);
  float* g = geometry->data_ptr<float>();
  int64_t* t = ctype->data_ptr<int64_t>();
  for (std::size_t i = 0; i < n; ++i) {
    const SelectorCandidate& c = in.candidates[i];
    for (int k = 0; k < 3; ++k) g[i * gf + k] = static_cast<float>(c.feature[k]);
    if (gf > 3) g[i * gf + 3] = static_cast<float>(PathFeature(c, in.agent));
    if (gf > 4) g[i * gf + 4] = static_cast<float>(VisitFeature(c));
    t[i] = c.type == CandidateType::kTarget ? 1 : c.followed && info.candidate_types > 2 ? 2 : 0;
  }
}

// The paper decodes one token (argmax, ties to the lowest index); sampling wants the softmax
// itself, in double over the n logits.
std::vector<double> LearnedSelector::Impl::Probabilities(const std::vector<double>& logits) const {
  const std::size_t n = logits.size();
  const double mx = *std::max_element(logits.begin(), logits.end());
  std::vector<double> p(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = std::exp(logits[i] - mx);
    sum += p[i];
  }
  for (double& v : p) v /= sum;
  if (!options.sample) {
    const std::size_t best =
        static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
    std::fill(p.begin(), p.end(), 0.0);
    p[best] = 1.0;
  }
  return p;
}

// Errors leave the cache and counters unchanged, so only a successful decision makes its hits
// most recent, caches its new embeddings and counts.
void LearnedSelector::Impl::Commit(const SelectorInput& in, EgoInputs* ego) {
  std::lock_guard<std::mutex> lock(cache_mutex);
  for (uint64_t id : ego->hits) {
    auto it = cache.find(id);
    if (it != cache.end()) lru.splice(lru.begin(), lru, it->second.lru);
  }
  for (std::size_t r = 0; r < ego->to_encode.size(); ++r) {
    const std::size_t i = ego->to_encode[r];
    const uint64_t id = in.image_ids.empty() ? 0 : in.image_ids[i];
    if (id != 0) Insert(id, std::move(ego->rows[r]));
  }
  const LearnedSelectorCounters& delta = ego->delta;
  counters.selects += 1;
  counters.cache_hits += delta.cache_hits;
  counters.cache_misses += delta.cache_misses;
  counters.encodes += delta.encodes;
  counters.encoder_calls += delta.encoder_calls;
  counters.missing_images += delta.missing_images;
}

LearnedSelectorCounters LearnedSelector::counters() const {
  std::lock_guard<std::mutex> lock(impl_->cache_mutex);
  return impl_->counters;
}

void LearnedSelector::ResetCounters() {
  std::lock_guard<std::mutex> lock(impl_->cache_mutex);
  impl_->counters = LearnedSelectorCounters{};
}

std::size_t LearnedSelector::cache_size() const {
  std::lock_guard<std::mutex> lock(impl_->cache_mutex);
  return impl_->cache.size();
}

void LearnedSelector::ClearCache() {
  std::lock_guard<std::mutex> lock(impl_->cache_mutex);
  impl_->cache.clear();
  impl_->lru.clear();
}

const std::vector<std::string>& LearnedSelector::categories() const {
  return impl_->info.categories;
}
int LearnedSelector::embed_dim() const { return impl_->info.embed_dim; }
int LearnedSelector::bev_size() const { return impl_->info.bev_size; }
int LearnedSelector::ego_size() const { return impl_->info.ego_size; }
int LearnedSelector::max_candidates() const { return impl_->info.max_candidates; }
const std::string& LearnedSelector::model_dir() const { return impl_->dir; }

}  // namespace intentnav::policy
