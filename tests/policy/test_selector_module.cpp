// Selector modules loaded with dlopen: the search path, the ABI checks, and a module's
// answers and failures reaching the host as statuses. The modules are the C99 test modules
// of tests/policy/test_modules (built into INTENTNAV_TEST_MODULE_DIR).
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "intentnav/config/yaml_config.h"
#include "intentnav/intentnav.h"
#include "intentnav/policy/selector.h"
#include "intentnav/policy/selector_module.h"
#include "intentnav/runtime/navigator.h"

namespace intentnav::policy {
namespace {

class SelectorModule : public ::testing::Test {
 protected:
  void SetUp() override { ::setenv("INTENTNAV_MODULE_PATH", INTENTNAV_TEST_MODULE_DIR, 1); }
  void TearDown() override { ::unsetenv("INTENTNAV_MODULE_PATH"); }
};

SelectorInput ThreeFrontiers(const std::string& goal) {
  SelectorInput in;
  in.goal = goal;
  for (int k = 0; k < 3; ++k) {
    SelectorCandidate c;
    c.world = Eigen::Vector2d(1.0 + k, 0.0);
    c.feature = {0.1 * (k + 1), 0.0, 1.0};
    in.candidates.push_back(c);
  }
  in.image_ids = {1, 2, 3};
  in.images.assign(3, cv::Mat());
  return in;
}

TEST(SelectorModuleName, OnlyPlainLowerCaseNamesAreModules) {
  EXPECT_TRUE(IsSelectorModuleName("learned"));
  EXPECT_TRUE(IsSelectorModuleName("vlm_2"));
  for (const char* bad : {"", "Learned", "2x", "../x", "a/b", "a.b", "a-b", "a b", "_x"}) {
    EXPECT_FALSE(IsSelectorModuleName(bad)) << bad;
  }
  EXPECT_TRUE(IsSelectorModuleName(std::string(32, 'a')));
  EXPECT_FALSE(IsSelectorModuleName(std::string(33, 'a')));
  EXPECT_TRUE(IsBuiltinSelector("nearest"));
  EXPECT_FALSE(IsBuiltinSelector("learned"));
  EXPECT_EQ(SelectorModuleFileName("learned"),
            "libintentnav-learned.so." + std::to_string(INTENTNAV_VERSION_MAJOR));
  EXPECT_EQ(SelectorModulePackage("learned"), "intentnav-learned");
}

TEST_F(SelectorModule, SearchPathStartsWithTheEnvironmentThenTheInstall) {
  ::setenv("INTENTNAV_MODULE_PATH", "/first::/second", 1);
  const std::vector<std::string> dirs = SelectorModuleSearchPath();
  ASSERT_GE(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/first");
  EXPECT_EQ(dirs[1], "/second");  // empty entries are skipped
  EXPECT_EQ(dirs[2].substr(dirs[2].size() - 18), "/intentnav/modules");
  EXPECT_EQ(dirs.back(), INTENTNAV_INSTALLED_MODULE_DIR);
}

TEST_F(SelectorModule, AModuleAnswersThroughTheSelectorInterface) {
  std::unique_ptr<Selector> s;
  const Status st = MakeSelector("uniform", 7, &s);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_STREQ(s->name(), "uniform");
  EXPECT_TRUE(s->wants_images());
  EXPECT_TRUE(s->NeedsImage(1));  // the module asks for odd frame ids only
  EXPECT_FALSE(s->NeedsImage(2));
  std::vector<double> p;
  ASSERT_TRUE(s->Select(ThreeFrontiers("chair"), &p).ok());
  ASSERT_EQ(p.size(), 3u);
  for (double v : p) EXPECT_DOUBLE_EQ(v, 1.0 / 3.0);
  // The stages the module reports (its optional last_timing) reach the host as they are.
  policy::SelectorTiming t;
  ASSERT_TRUE(s->LastTiming(&t));
  EXPECT_DOUBLE_EQ(t.encode_s, 0.001);
  EXPECT_DOUBLE_EQ(t.transport_s, 0.002);
  EXPECT_DOUBLE_EQ(t.parse_s, 0.0005);
  // The host checks the input before the module sees it.
  SelectorInput empty = ThreeFrontiers("chair");
  empty.candidates.clear();
  EXPECT_EQ(s->Select(empty, &p).code(), StatusCode::kInvalidArgument);
}

TEST_F(SelectorModule, AModuleBuiltBeforeLastTimingStillLoadsAndReportsNoStages) {
  std::unique_ptr<Selector> s;
  const Status st = MakeSelector("shorttable", 7, &s);
  ASSERT_TRUE(st.ok()) << st.message();
  std::vector<double> p;
  ASSERT_TRUE(s->Select(ThreeFrontiers("chair"), &p).ok());
  policy::SelectorTiming t;
  EXPECT_FALSE(s->LastTiming(&t));  // the host never reads past the module's struct_size
}

TEST_F(SelectorModule, ModuleFailuresAreStatusesWithTheModulesReason) {
  std::unique_ptr<Selector> s;
  Status st = MakeSelector("uniform", 0, "fail", &s);
  EXPECT_EQ(st.code(), StatusCode::kIo);
  EXPECT_NE(st.message().find("cannot be read"), std::string::npos) << st.message();
  EXPECT_EQ(s, nullptr);
  ASSERT_TRUE(MakeSelector("uniform", 0, &s).ok());
  std::vector<double> p = {0.5};
  st = s->Select(ThreeFrontiers("fail"), &p);
  EXPECT_EQ(st.code(), StatusCode::kSelectorFailed);
  EXPECT_NE(st.message().find("asked to fail"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("uniform"), std::string::npos) << st.message();
  EXPECT_EQ(p.size(), 1u);  // untouched on failure
  // An invalid distribution goes back as it is: the navigator's check counts it.
  ASSERT_TRUE(s->Select(ThreeFrontiers("invalid"), &p).ok());
  int index = -1;
  std::mt19937 rng(1);
  EXPECT_EQ(Decide(p, &rng, &index).code(), StatusCode::kInvalidArgument);
}

TEST_F(SelectorModule, MissingModuleIsModuleNotFoundNamingTheFile) {
  std::unique_ptr<Selector> s;
  const Status st = MakeSelector("nosuchmodule", 0, &s);
  EXPECT_EQ(st.code(), StatusCode::kModuleNotFound);
  EXPECT_NE(st.message().find("libintentnav-nosuchmodule.so."), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("INTENTNAV_MODULE_PATH"), std::string::npos) << st.message();
  EXPECT_LE(st.message().size(), 512u);
  EXPECT_EQ(s, nullptr);
}

TEST_F(SelectorModule, AFileThatIsNotALibraryIsModuleNotFoundWithTheLoadersReason) {
  std::unique_ptr<Selector> s;
  const Status st = MakeSelector("garbage", 0, &s);
  EXPECT_EQ(st.code(), StatusCode::kModuleNotFound);
  EXPECT_NE(st.message().find("did not load"), std::string::npos) << st.message();
}

TEST_F(SelectorModule, ModulesOfAnotherAbiAreRefused) {
  std::unique_ptr<Selector> s;
  Status st = MakeSelector("wrongabi", 0, &s);
  EXPECT_EQ(st.code(), StatusCode::kModuleVersion);
  EXPECT_NE(st.message().find("module ABI 2"), std::string::npos) << st.message();
  st = MakeSelector("noentry", 0, &s);
  EXPECT_EQ(st.code(), StatusCode::kModuleVersion);
  EXPECT_NE(st.message().find("intentnav_selector_module_entry"), std::string::npos)
      << st.message();
  EXPECT_EQ(s, nullptr);
}

TEST_F(SelectorModule, MalformedNamesNeverReachTheFileSystem) {
  std::unique_ptr<Selector> s;
  for (const char* bad : {"../../etc/passwd", "a/b", "Learned", ""}) {
    EXPECT_EQ(MakeSelector(bad, 0, &s).code(), StatusCode::kInvalidArgument) << bad;
  }
}

TEST_F(SelectorModule, ConfigurationAcceptsModuleNamesAndRejectsOthers) {
  runtime::NavigatorOptions o;
  EXPECT_TRUE(config::ParseNavigatorOptions("selection:\n  selector: uniform\n", &o).ok());
  EXPECT_EQ(o.selection.selector, "uniform");
  const Status st = config::ParseNavigatorOptions("selection:\n  selector: ../x\n", &o);
  EXPECT_EQ(st.code(), StatusCode::kConfigInvalidValue);
  EXPECT_NE(st.message().find("selection.selector"), std::string::npos) << st.message();
}

TEST_F(SelectorModule, TheModulesOwnSectionReachesItAsYaml) {
  runtime::NavigatorOptions o;
  const Status parsed =
      config::ParseNavigatorOptions("selection:\n  selector: uniform\nuniform:\n  reject: 1\n", &o);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  EXPECT_NE(o.selection.module_options.find("reject: 1"), std::string::npos)
      << o.selection.module_options;
  std::unique_ptr<runtime::Navigator> nav;
  const Status st = runtime::Navigator::Create(o, &nav);
  EXPECT_EQ(st.code(), StatusCode::kConfigUnknownKey);
  EXPECT_NE(st.message().find("uniform.reject"), std::string::npos) << st.message();
  EXPECT_EQ(nav, nullptr);
  // Without the key the module is made; a section for a module not selected stays unknown.
  runtime::NavigatorOptions plain;
  ASSERT_TRUE(config::ParseNavigatorOptions(
                  "selection:\n  selector: uniform\nuniform:\n  labels: short\n", &plain)
                  .ok());
  EXPECT_TRUE(runtime::Navigator::Create(plain, &nav).ok());
  runtime::NavigatorOptions other;
  EXPECT_EQ(
      config::ParseNavigatorOptions("selection:\n  selector: nearest\nuniform: {a: 1}\n", &other)
          .code(),
      StatusCode::kConfigUnknownKey);
  EXPECT_EQ(config::ParseNavigatorOptions("selection:\n  selector: uniform\nuniform: [1]\n", &other)
                .code(),
            StatusCode::kConfigInvalidValue);
}

}  // namespace
}  // namespace intentnav::policy
