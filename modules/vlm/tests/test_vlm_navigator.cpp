// The VLM selector in a navigator, configured as a firmware would (selection.selector: vlm,
// the vlm: section, selection.fallback): a live server decides, a dead one leaves the
// decision to the fallback, counted as a selector error, and update still succeeds.
#include <gtest/gtest.h>
#include <stdlib.h>

#include "reliability/reliability_rig.h"
#include "server_process.h"

namespace intentnav::vlm {
namespace {

using intentnav::reliability::FastOptions;
using intentnav::reliability::Rig;
using testing::ServerProcess;

const std::string kPython = INTENTNAV_VLM_TEST_PYTHON3;
const std::string kScript = std::string(INTENTNAV_VLM_TEST_DIR) + "/misbehaving_server.py";

class VlmNavigator : public ::testing::Test {
 protected:
  void SetUp() override { setenv("INTENTNAV_MODULE_PATH", INTENTNAV_VLM_TEST_MODULE_DIR, 1); }
  void TearDown() override { unsetenv("INTENTNAV_MODULE_PATH"); }

  static runtime::NavigatorOptions Options(const std::string& endpoint) {
    runtime::NavigatorOptions o = FastOptions();
    o.selection.selector = "vlm";
    o.selection.module_options = "endpoint: " + endpoint + "\ntimeout_ms: 3000\nretries: 0\n";
    o.selection.fallback = "nearest";
    o.selection.timeout = 10.0;
    return o;
  }

  // The first decision of a search from the room's centre.
  static runtime::DecisionRecord FirstDecision(Rig* rig, runtime::UpdateResult* r) {
    EXPECT_TRUE(rig->nav().SetGoal("chair").ok());
    rig->LookAround();
    const Status s = rig->Step(r);
    EXPECT_TRUE(s.ok()) << s.message();
    runtime::DecisionRecord d;
    EXPECT_TRUE(rig->nav().LastDecision(&d).ok());
    return d;
  }
};

TEST_F(VlmNavigator, ALiveServerDecides) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, kScript, "--mode", "ok"}));
  Rig rig(Options(server.endpoint()));
  runtime::UpdateResult r;
  const runtime::DecisionRecord d = FirstDecision(&rig, &r);
  EXPECT_TRUE(r.new_decision);
  EXPECT_FALSE(r.fallback);
  EXPECT_EQ(d.selector, "vlm");
  EXPECT_EQ(d.chosen, 0);  // the misbehaving server's "ok" names the first label
  EXPECT_EQ(rig.nav().selector_stats().answered, 1u);
  // The module's stages reach the navigator's latency report, within the worker's time.
  const runtime::LatencyReport lat = rig.nav().Latency();
  const runtime::LatencySummary& sel = lat[runtime::LatencyModule::kSelection];
  const runtime::LatencySummary& net = lat[runtime::LatencyModule::kSelectorTransport];
  ASSERT_EQ(net.count, 1u);
  EXPECT_EQ(lat[runtime::LatencyModule::kSelectorEncode].count, 1u);
  EXPECT_EQ(lat[runtime::LatencyModule::kSelectorParse].count, 1u);
  EXPECT_GT(net.max_ms, 0.0);
  EXPECT_LE(net.max_ms + lat[runtime::LatencyModule::kSelectorEncode].max_ms, sel.max_ms + 1e-6);
}

TEST_F(VlmNavigator, ADeadServerLeavesTheDecisionToTheFallback) {
  Rig rig(Options(testing::DeadEndpoint(kPython, kScript)));
  runtime::UpdateResult r;
  const runtime::DecisionRecord d = FirstDecision(&rig, &r);
  EXPECT_TRUE(r.new_decision);
  EXPECT_TRUE(r.fallback);
  EXPECT_TRUE(r.has_waypoint);
  EXPECT_EQ(d.selector, "nearest");
  EXPECT_NE(d.failure.find("vlm"), std::string::npos) << d.failure;
  EXPECT_EQ(rig.nav().selector_stats().errors, 1u);
  EXPECT_EQ(rig.nav().selector_stats().fallbacks, 1u);
  // A failed request reports no stages.
  EXPECT_EQ(rig.nav().Latency()[runtime::LatencyModule::kSelectorTransport].count, 0u);
}

}  // namespace
}  // namespace intentnav::vlm
