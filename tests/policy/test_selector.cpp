#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "intentnav/policy/selector.h"

namespace intentnav::policy {
namespace {

SelectorCandidate Frontier(double x, double y, double bearing, double geodesic = NAN) {
  SelectorCandidate c;
  c.world = Eigen::Vector2d(x, y);
  c.feature = {std::hypot(x, y) / 22.4, std::sin(bearing), std::cos(bearing)};
  c.geodesic = geodesic;
  return c;
}

std::vector<double> RunSelector(const std::string& name, const SelectorInput& in) {
  std::unique_ptr<Selector> s;
  EXPECT_TRUE(MakeSelector(name, 1, &s).ok());
  std::vector<double> p;
  EXPECT_TRUE(s->Select(in, &p).ok());
  EXPECT_NEAR(std::accumulate(p.begin(), p.end(), 0.0), 1.0, 1e-12);
  return p;
}

TEST(Selector, Baselines) {
  SelectorInput in;
  in.goal = "chair";
  in.candidates = {Frontier(4, 0, 0.0, 9.0), Frontier(0, 2, 1.5, 2.5), Frontier(-3, 0, 3.1, 3.0)};
  // nearest: geodesic 2.5 wins over Euclidean-closer-looking candidates.
  EXPECT_EQ(RunSelector("nearest", in), (std::vector<double>{0, 1, 0}));
  // Without geodesics, Euclidean: (0, 2) at 2 m.
  for (auto& c : in.candidates) c.geodesic = NAN;
  EXPECT_EQ(RunSelector("nearest", in), (std::vector<double>{0, 1, 0}));
  // heading: the one straight ahead.
  EXPECT_EQ(RunSelector("heading", in), (std::vector<double>{1, 0, 0}));
  // random: uniform over frontiers.
  const auto pr = RunSelector("random", in);
  for (double v : pr) EXPECT_NEAR(v, 1.0 / 3.0, 1e-12);
  // A verified target (last) is chosen by every baseline.
  SelectorCandidate t = Frontier(1, 1, 0.7);
  t.type = CandidateType::kTarget;
  in.candidates.push_back(t);
  for (const char* name : {"random", "nearest", "heading"}) {
    EXPECT_EQ(RunSelector(name, in), (std::vector<double>{0, 0, 0, 1})) << name;
  }
}

TEST(Selector, DecideSamplesTheDistribution) {
  std::mt19937 rng(5);
  std::vector<int> hits(4, 0);
  for (int i = 0; i < 40000; ++i) {
    int k = -1;
    ASSERT_TRUE(Decide({0.1, 0.2, 0.3, 0.4}, &rng, &k).ok());
    ++hits[k];
  }
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(hits[k] / 40000.0, 0.1 * (k + 1), 0.01);
  int k = -1;
  ASSERT_TRUE(Decide({0, 1, 0}, &rng, &k).ok());
  EXPECT_EQ(k, 1);
  EXPECT_EQ(Decide({0.5, 0.6}, &rng, &k).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Decide({-0.5, 1.5}, &rng, &k).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Decide({NAN, 1.0}, &rng, &k).code(), StatusCode::kNonFinite);
}

TEST(Selector, BadInput) {
  std::unique_ptr<Selector> s;
  EXPECT_EQ(MakeSelector("Nearest", 0, &s).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeSelector("nosuchselector", 0, &s).code(), StatusCode::kModuleNotFound);
  ASSERT_TRUE(MakeSelector("nearest", 0, &s).ok());
  std::vector<double> p;
  SelectorInput in;
  EXPECT_EQ(s->Select(in, &p).code(), StatusCode::kInvalidArgument);  // no candidates
  in.candidates.resize(33);
  EXPECT_EQ(s->Select(in, &p).code(), StatusCode::kInvalidArgument);
  in.candidates.resize(2);
  in.candidates[0].type = CandidateType::kTarget;  // target not last
  EXPECT_EQ(s->Select(in, &p).code(), StatusCode::kInvalidArgument);
  in.candidates[0].type = CandidateType::kFrontier;
  in.candidates[1].geodesic = INFINITY;  // unreachable candidates must be dropped first
  EXPECT_EQ(s->Select(in, &p).code(), StatusCode::kNonFinite);
}

TEST(Selector, LearnedIsAModuleLoadedOnDemand) {
  // "learned" is libintentnav-learned.so.1: in builds with libtorch the build tree has it
  // (it loads, and then misses this model directory); otherwise the message names the
  // package that provides it.
  std::unique_ptr<Selector> s;
  const Status st = MakeSelector("learned", 0, "/any/model", &s);
#ifdef INTENTNAV_HAVE_LEARNED_MODULE
  EXPECT_EQ(st.code(), StatusCode::kIo) << st.message();
#else
  EXPECT_EQ(st.code(), StatusCode::kModuleNotFound) << st.message();
  EXPECT_NE(st.message().find("intentnav-learned"), std::string::npos) << st.message();
#endif
  EXPECT_EQ(s, nullptr);
}

}  // namespace
}  // namespace intentnav::policy
