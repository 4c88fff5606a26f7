// intentnav-sim bench's --endpoint / --module-option, merged over a module's YAML section.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/benchmark/module_options.h"

namespace intentnav::sim {
namespace {

TEST(ModuleOptions, EndpointAndSettingsMergeOverTheConfiguredSection) {
  std::string section = "endpoint: http://a/v1\nmodel: m\n";
  ASSERT_TRUE(
      MergeModuleOptions("http://b/v1", {"timeout_ms=8000", "dialect=lmdeploy"}, &section).ok());
  const YAML::Node n = YAML::Load(section);
  EXPECT_EQ(n["endpoint"].as<std::string>(), "http://b/v1");
  EXPECT_EQ(n["model"].as<std::string>(), "m");
  EXPECT_EQ(n["timeout_ms"].as<int>(), 8000);
  EXPECT_NE(n["timeout_ms"].Tag(), "!");  // a plain number, not the string '8000'
  EXPECT_EQ(n["dialect"].as<std::string>(), "lmdeploy");
}

TEST(ModuleOptions, NothingGivenLeavesTheSectionAlone) {
  std::string section = "endpoint: http://a/v1\n";
  ASSERT_TRUE(MergeModuleOptions("", {}, &section).ok());
  EXPECT_EQ(section, "endpoint: http://a/v1\n");
  section.clear();
  ASSERT_TRUE(MergeModuleOptions("http://c/v1", {}, &section).ok());
  EXPECT_EQ(YAML::Load(section)["endpoint"].as<std::string>(), "http://c/v1");
}

TEST(ModuleOptions, MalformedSettingsAreRefusedAndLeaveTheSection) {
  std::string section = "endpoint: http://a/v1\n";
  EXPECT_EQ(MergeModuleOptions("", {"timeout_ms"}, &section).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MergeModuleOptions("", {"=1"}, &section).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(MergeModuleOptions("", {"retries=[1, 2]"}, &section).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(section, "endpoint: http://a/v1\n");
}

TEST(ModuleOptions, TheBenchRefusesThemForABuiltInSelector) {
  BenchmarkRequest req;
  req.houses = 1;
  req.episodes_per_house = 1;
  req.selector = "nearest";
  req.endpoint = "http://127.0.0.1:9/v1";
  BenchmarkOptions options;
  std::vector<Episode> eps;
  const Status s = PrepareBenchmark(req, &options, &eps);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("--endpoint"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace intentnav::sim
