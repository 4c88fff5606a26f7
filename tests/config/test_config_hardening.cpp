// Configuration input that is hostile or careless: files that are not small regular files,
// YAML that a lenient reader would half-accept, and messages that must not echo contents.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "intentnav/config/config_file.h"
#include "intentnav/config/echo.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/config/yaml_section.h"

namespace intentnav::config {
namespace {

std::string TempPath(const char* name) {
  return "/tmp/intentnav_config_hardening_" + std::to_string(getpid()) + "_" + name;
}

TEST(Echo, CutsTo64BytesAndEscapesToPrintableAscii) {
  EXPECT_EQ(Echo("chair"), "'chair'");
  EXPECT_EQ(Echo(std::string("a\0b", 3)), "'a\\x00b'");
  EXPECT_EQ(Echo("\x1b[2J\n'\\"), "'\\x1b[2J\\x0a\\'\\\\'");
  const std::string long_input(1 << 20, 'x');
  EXPECT_EQ(Echo(long_input), "'" + std::string(64, 'x') + "'...");
  EXPECT_EQ(Printable("\xff ok", 3), "\\xff o...");
}

TEST(QuotedKey, QuotesNamesAndDescribesAnythingElse) {
  EXPECT_EQ(QuotedKey("frontier.min_cells"), "'frontier.min_cells'");
  const std::string shadow = "root:$6$salt$SECRET:19000:0:99999:7:::";
  const std::string q = QuotedKey(shadow);
  EXPECT_EQ(q.find("SECRET"), std::string::npos) << q;
  EXPECT_NE(q.find(std::to_string(shadow.size())), std::string::npos) << q;
  EXPECT_EQ(QuotedKey(std::string(65, 'a')).find("aaaa"), std::string::npos);
}

TEST(ReadConfigFile, RefusesWhatIsNotASmallRegularFile) {
  std::string text;
  EXPECT_EQ(ReadConfigFile("/dev/zero", &text).code(), StatusCode::kConfigFileRejected);
  EXPECT_EQ(ReadConfigFile("/tmp", &text).code(), StatusCode::kConfigFileRejected);
  EXPECT_EQ(ReadConfigFile("/nonexistent/x.yaml", &text).code(), StatusCode::kIo);
  const std::string fifo = TempPath("fifo");
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ReadConfigFile(fifo, &text).code(), StatusCode::kConfigFileRejected);  // no wait
  std::remove(fifo.c_str());

  const std::string big = TempPath("big.yaml");
  FILE* f = std::fopen(big.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(ftruncate(fileno(f), kMaxConfigFileBytes + 1), 0);
  std::fclose(f);
  const Status s = ReadConfigFile(big, &text);
  EXPECT_EQ(s.code(), StatusCode::kConfigFileRejected);
  EXPECT_NE(s.message().find("1048576"), std::string::npos) << s.message();
  // Exactly the limit is read.
  ASSERT_EQ(truncate(big.c_str(), kMaxConfigFileBytes), 0);
  ASSERT_TRUE(ReadConfigFile(big, &text).ok());
  EXPECT_EQ(text.size(), kMaxConfigFileBytes);
  std::remove(big.c_str());
}

TEST(StrictYaml, RefusesWhatALenientReaderHalfAccepts) {
  runtime::NavigatorOptions o;
  const auto code = [&o](const char* yaml) { return ParseNavigatorOptions(yaml, &o).code(); };
  EXPECT_EQ(code("map: {resolution: 0.1, resolution: 0.2}"), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(code("map: {resolution: 0.1}\n---\nmap: {resolution: 0.2}\n"),
            StatusCode::kConfigParse);
  // A lone ',' made yaml-cpp 0.7's LoadAll loop forever, allocating (fuzz_capi_config).
  EXPECT_EQ(code(","), StatusCode::kConfigParse);
  EXPECT_EQ(code("map: {resolution: 0.1}\n,\n"), StatusCode::kConfigParse);
  EXPECT_EQ(code(",\n,\n,"), StatusCode::kConfigParse);
  EXPECT_EQ(code("frontier: {max_count: '8'}"), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(code("depth: {near_field: yes}"), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(code("depth: {near_field: True}"), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(code("pose_history: {capacity: -1}"), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(code("target: {category_max_shift: {zebra: 1}}"), StatusCode::kConfigUnknownKey);
  // A file's own categories are the ones its maps are checked against.
  EXPECT_TRUE(ParseNavigatorOptions("target: {categories: [zebra], category_max_shift: {zebra: 1},"
                                    " aliases: {zebra: [horse]}}",
                                    &o)
                  .ok());
  EXPECT_EQ(o.target.category_max_shift.at("zebra"), 1.0);
  // A custom category list keeps the default maps (their keys are not checked).
  EXPECT_TRUE(ParseNavigatorOptions("target: {categories: [chair]}", &o).ok());
  // Values are never quoted back.
  const Status s = ParseNavigatorOptions("map: {resolution: SECRETVALUE}", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(s.message().find("SECRETVALUE"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace intentnav::config
