// libintentnav-vlm.so through the core's module loader, as a configuration reaches it: the
// `vlm:` section of the navigator YAML becomes the module's options, its errors come back by
// name, and a decision against a live server goes through the C table.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <memory>

#include "decision_fixture.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/policy/selector.h"
#include "intentnav/runtime/navigator_options.h"
#include "server_process.h"

namespace intentnav::vlm {
namespace {

using testing::ServerProcess;

const std::string kPython = INTENTNAV_VLM_TEST_PYTHON3;
const std::string kScript = std::string(INTENTNAV_VLM_TEST_DIR) + "/misbehaving_server.py";

// The build's module directory, as a statically linked firmware would set it.
class VlmModule : public ::testing::Test {
 protected:
  void SetUp() override { setenv("INTENTNAV_MODULE_PATH", INTENTNAV_VLM_TEST_MODULE_DIR, 1); }
  void TearDown() override { unsetenv("INTENTNAV_MODULE_PATH"); }
};

policy::SelectorInput Input(const DecisionInput& d) {
  policy::SelectorInput in;
  in.goal = d.goal;
  in.agent_yaw = d.agent_yaw;
  in.prompt = d.prompt;
  in.bev = d.bev;
  for (const DecisionCandidate& c : d.candidates) {
    policy::SelectorCandidate s;
    s.type = c.target ? policy::CandidateType::kTarget : policy::CandidateType::kFrontier;
    s.world = {c.x, c.y};
    s.feature = {c.feature[0], c.feature[1], c.feature[2]};
    in.candidates.push_back(s);
    in.images.push_back(c.image);
    in.image_ids.push_back(0);
  }
  return in;
}

TEST_F(VlmModule, TheConfigurationsSectionReachesTheModule) {
  ServerProcess server;
  ASSERT_TRUE(server.Start({kPython, kScript, "--mode", "ok"}));
  runtime::NavigatorOptions o;
  ASSERT_TRUE(config::ParseNavigatorOptions("selection:\n  selector: vlm\nvlm:\n  endpoint: " +
                                                server.endpoint() + "\n  timeout_ms: 3000\n",
                                            &o)
                  .ok());
  std::unique_ptr<policy::Selector> s;
  const Status made = policy::MakeSelector("vlm", 0, "", o.selection.module_options, &s);
  ASSERT_TRUE(made.ok()) << made.message();
  EXPECT_STREQ(s->name(), "vlm");
  EXPECT_TRUE(s->wants_images());
  std::vector<double> p;
  const Status st = s->Select(Input(testing::MakeDecision(3)), &p);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(p, (std::vector<double>{1.0, 0.0, 0.0}));
}

TEST_F(VlmModule, ItsErrorsComeBackByName) {
  std::unique_ptr<policy::Selector> s;
  Status st =
      policy::MakeSelector("vlm", 0, "", "endpoint: http://127.0.0.1:9/v1\nretires: 2\n", &s);
  EXPECT_EQ(st.code(), StatusCode::kConfigUnknownKey);
  EXPECT_NE(st.message().find("'vlm.retires'"), std::string::npos) << st.message();
  st = policy::MakeSelector("vlm", 0, "", "", &s);
  EXPECT_EQ(st.code(), StatusCode::kConfigInvalidValue);
  EXPECT_NE(st.message().find("'vlm.endpoint'"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace intentnav::vlm
