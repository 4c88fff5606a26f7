// The VLM selector against real server processes on 127.0.0.1: intentnav-serve with the
// shipped model, and misbehaving_server.py in each of its modes. Every failure must come
// back as an error status with its counter, never a hang: each decision runs under a 10 s
// watchdog (a hang check only; no test asserts how long anything took).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <future>
#include <memory>
#include <ostream>

#include "decision_fixture.h"
#include "intentnav/vlm/vlm_selector.h"
#include "server_process.h"

namespace intentnav::vlm {
namespace {

using testing::MakeDecision;
using testing::ServerProcess;

const std::string kPython = INTENTNAV_VLM_TEST_PYTHON3;
const std::string kScript = std::string(INTENTNAV_VLM_TEST_DIR) + "/misbehaving_server.py";

VlmOptions Options(const std::string& endpoint) {
  VlmOptions o;
  o.endpoint = endpoint;
  o.connect_timeout_ms = 500;
  o.timeout_ms = 1500;
  o.retries = 1;
  o.breaker_failures = 100;
  o.bev_size = 64;
  o.ego_size = 32;
  return o;
}

std::unique_ptr<VlmSelector> MakeSelector(const VlmOptions& o) {
  std::unique_ptr<VlmSelector> s;
  EXPECT_TRUE(VlmSelector::Create(o, &s).ok());
  return s;
}

// One decision under the hang watchdog.
Status Decide(VlmSelector* s, const DecisionInput& in, std::vector<double>* p) {
  auto f = std::async(std::launch::async, [&] { return s->Select(in, p); });
  if (f.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "the decision did not return (hang)";
    f.wait();  // the selection timeout ends it; a failure is already recorded
  }
  return f.get();
}

std::string DeadEndpoint() { return testing::DeadEndpoint(kPython, kScript); }

struct Misbehaviour {
  const char* mode;
  StatusCode code;
  uint64_t VlmCounters::*counter;
};

// gtest names the parameter in test listings (ctest's names) by this, not by its bytes.
void PrintTo(const Misbehaviour& m, std::ostream* os) { *os << m.mode; }

class MisbehavingServer : public ::testing::TestWithParam<Misbehaviour> {};

TEST_P(MisbehavingServer, GivesAnErrorStatusAndCountsIt) {
  const Misbehaviour m = GetParam();
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, kScript, "--mode", m.mode, "--delay", "30"}));
  auto s = MakeSelector(Options(server.endpoint()));
  ASSERT_TRUE(s);
  std::vector<double> p;
  const Status st = Decide(s.get(), MakeDecision(3), &p);
  EXPECT_EQ(st.code(), m.code) << st.message();
  const VlmCounters c = s->counters();
  EXPECT_EQ(c.*m.counter, 1u) << m.mode;
  EXPECT_EQ(c.failures(), 1u);
  EXPECT_EQ(c.answered, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Modes, MisbehavingServer,
    ::testing::Values(
        Misbehaviour{"slow", StatusCode::kTimeout, &VlmCounters::timeouts},
        Misbehaviour{"http500", StatusCode::kSelectorFailed, &VlmCounters::http_errors},
        Misbehaviour{"http429", StatusCode::kSelectorFailed, &VlmCounters::http_errors},
        Misbehaviour{"malformed", StatusCode::kSelectorFailed, &VlmCounters::malformed},
        Misbehaviour{"unknown_label", StatusCode::kSelectorFailed, &VlmCounters::unknown_labels},
        Misbehaviour{"empty", StatusCode::kSelectorFailed, &VlmCounters::empty_answers},
        Misbehaviour{"refusal", StatusCode::kSelectorFailed, &VlmCounters::refusals},
        Misbehaviour{"close_mid_body", StatusCode::kIo, &VlmCounters::closed}),
    [](const ::testing::TestParamInfo<Misbehaviour>& i) { return std::string(i.param.mode); });

TEST(VlmServers, AWellBehavedServerDecides) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, kScript, "--mode", "ok"}));
  auto s = MakeSelector(Options(server.endpoint()));
  std::vector<double> p;
  ASSERT_TRUE(Decide(s.get(), MakeDecision(3), &p).ok());
  EXPECT_EQ(p, (std::vector<double>{1.0, 0.0, 0.0}));  // the server names the first label
  EXPECT_EQ(s->counters().answered, 1u);
  EXPECT_EQ(s->Summary().rfind("vlm: 1 decisions, 1 answered, 0 failed", 0), 0u) << s->Summary();
}

TEST(VlmServers, A503IsRetriedWithinTheDecision) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, kScript, "--mode", "busy_once"}));
  auto s = MakeSelector(Options(server.endpoint()));
  std::vector<double> p;
  ASSERT_TRUE(Decide(s.get(), MakeDecision(2), &p).ok());
  EXPECT_EQ(s->counters().retries, 1u);
  EXPECT_EQ(s->counters().answered, 1u);
}

TEST(VlmServers, ADownServerIsAConnectErrorAndCreateStillSucceeds) {
  auto s = MakeSelector(Options(DeadEndpoint()));
  ASSERT_TRUE(s);
  std::vector<double> p;
  EXPECT_EQ(Decide(s.get(), MakeDecision(2), &p).code(), StatusCode::kIo);
  EXPECT_EQ(s->counters().connect_errors, 1u);
  EXPECT_EQ(s->counters().retries, 1u);
}

TEST(VlmServers, AServerKilledMidRunFailsTheNextDecision) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, kScript, "--mode", "ok"}));
  auto s = MakeSelector(Options(server.endpoint()));
  std::vector<double> p;
  ASSERT_TRUE(Decide(s.get(), MakeDecision(2), &p).ok());
  server.Kill();
  EXPECT_EQ(Decide(s.get(), MakeDecision(2), &p).code(), StatusCode::kIo);
  EXPECT_EQ(s->counters().connect_errors, 1u);
}

TEST(VlmServers, TheCircuitOpensAfterConsecutiveFailures) {
  VlmOptions o = Options(DeadEndpoint());
  o.retries = 0;
  o.breaker_failures = 2;
  o.breaker_cooldown_ms = 600000;  // stays open for the rest of the test
  auto s = MakeSelector(o);
  std::vector<double> p;
  EXPECT_EQ(Decide(s.get(), MakeDecision(2), &p).code(), StatusCode::kIo);
  EXPECT_EQ(Decide(s.get(), MakeDecision(2), &p).code(), StatusCode::kIo);
  EXPECT_EQ(Decide(s.get(), MakeDecision(2), &p).code(), StatusCode::kNotReady);
  const VlmCounters c = s->counters();
  EXPECT_EQ(c.connect_errors, 2u);
  EXPECT_EQ(c.breaker_skips, 1u);
}

TEST(VlmServers, IntentnavServeAnswersWithTheRestrictedSoftmax) {
  setenv("PYTHONPATH", INTENTNAV_VLM_TEST_TRAINING_DIR, 1);
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, "-m", "intentnav_training.serve", "--model",
                            INTENTNAV_VLM_TEST_MODEL_DIR, "--port", "0"}));
  VlmOptions o = Options(server.endpoint());
  o.timeout_ms = 8000;
  auto argmax = MakeSelector(o);
  o.decision = DecisionMode::kSample;
  auto sample = MakeSelector(o);
  std::vector<double> one_hot, softmax;
  const DecisionInput in = MakeDecision(4);
  ASSERT_TRUE(Decide(argmax.get(), in, &one_hot).ok());
  ASSERT_TRUE(Decide(sample.get(), in, &softmax).ok());
  ASSERT_EQ(softmax.size(), 4u);
  double sum = 0.0;
  for (double v : softmax) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  // The answer is the softmax's argmax, and every label got a logprob.
  const auto best = std::max_element(softmax.begin(), softmax.end()) - softmax.begin();
  EXPECT_EQ(one_hot[best], 1.0);
  for (double v : softmax) EXPECT_GT(v, 0.0);
  EXPECT_EQ(sample->counters().softmax_answers, 1u);

  // The same frames again, without pixels (needs_image said their URLs are cached): the
  // same answer.
  DecisionInput again = in;
  std::size_t frames = 0;
  for (std::size_t k = 0; k < again.candidates.size(); ++k) {
    DecisionCandidate& c = again.candidates[k];
    if (c.image.empty()) continue;
    c.image_id = 100 + k;
    ++frames;
  }
  std::vector<double> first, second;
  ASSERT_TRUE(Decide(sample.get(), again, &first).ok());  // fills the cache
  for (DecisionCandidate& c : again.candidates) {
    EXPECT_EQ(sample->NeedsImage(c.image_id), c.image_id == 0);
    c.image = cv::Mat();
  }
  ASSERT_TRUE(Decide(sample.get(), again, &second).ok());
  EXPECT_EQ(second, first);
  EXPECT_EQ(first, softmax);
  EXPECT_EQ(sample->counters().cached_images, frames);
  EXPECT_EQ(sample->counters().missing_images, 0u);
}

}  // namespace
}  // namespace intentnav::vlm
