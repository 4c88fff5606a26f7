// The `vlm:` section: defaults, every key's bounds, unknown keys, and the API key that
// comes only from the environment.
#include <gtest/gtest.h>
#include <stdlib.h>

#include "intentnav/vlm/vlm_options.h"

namespace intentnav::vlm {
namespace {

constexpr const char* kEndpoint = "endpoint: http://127.0.0.1:8000/v1\n";

TEST(VlmOptions, DefaultsNeedOnlyAnEndpoint) {
  VlmOptions o;
  ASSERT_TRUE(ParseVlmOptions(std::string(kEndpoint), &o).ok());
  EXPECT_EQ(o.endpoint, "http://127.0.0.1:8000/v1");
  EXPECT_EQ(o.dialect, Dialect::kVllm);
  EXPECT_EQ(o.label_style, LabelStyle::kIdToken);
  EXPECT_EQ(o.decision, DecisionMode::kArgmax);
  EXPECT_EQ(o.connect_timeout_ms, 1000);
  EXPECT_EQ(o.timeout_ms, 5000);
  EXPECT_EQ(o.retries, 1);
  EXPECT_TRUE(o.send_candidates);
}

TEST(VlmOptions, EveryKeyIsRead) {
  VlmOptions o;
  const Status s = ParseVlmOptions(
      "endpoint: https://gpu.local:8000/v1/\nmodel: nav-internvl3-2b\ndialect: lmdeploy\n"
      "api_key_env: NAV_KEY\nconnect_timeout_ms: 200\ntimeout_ms: 900\nretries: 2\n"
      "breaker_failures: 5\nbreaker_cooldown_ms: 1000\nbev_size: 448\nego_size: 224\n"
      "jpeg_quality: 80\nego_format: png\nlabel_style: letter\ndecision: sample\ntop_logprobs: 5\n"
      "send_candidates: false\nlog_level: debug\n",
      &o);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(o.endpoint, "https://gpu.local:8000/v1");  // the trailing '/' dropped
  EXPECT_EQ(o.model, "nav-internvl3-2b");
  EXPECT_EQ(o.dialect, Dialect::kLmdeploy);
  EXPECT_EQ(o.api_key_env, "NAV_KEY");
  EXPECT_EQ(o.connect_timeout_ms, 200);
  EXPECT_EQ(o.timeout_ms, 900);
  EXPECT_EQ(o.retries, 2);
  EXPECT_EQ(o.breaker_failures, 5);
  EXPECT_EQ(o.breaker_cooldown_ms, 1000);
  EXPECT_EQ(o.ego_size, 224);
  EXPECT_EQ(o.jpeg_quality, 80);
  EXPECT_EQ(o.ego_format, ImageFormat::kPng);
  EXPECT_EQ(o.label_style, LabelStyle::kLetter);
  EXPECT_EQ(o.decision, DecisionMode::kSample);
  EXPECT_EQ(o.top_logprobs, 5);
  EXPECT_FALSE(o.send_candidates);
  EXPECT_EQ(o.log_level, LogLevel::kDebug);
}

TEST(VlmOptions, OpenaiDialectSendsNoExtensionUnlessAsked) {
  VlmOptions o;
  ASSERT_TRUE(ParseVlmOptions(std::string(kEndpoint) + "dialect: openai\n", &o).ok());
  EXPECT_FALSE(o.send_candidates);
}

TEST(VlmOptions, UnknownKeysAreRefusedByName) {
  VlmOptions o;
  o.model = "unchanged";
  Status s = ParseVlmOptions(std::string(kEndpoint) + "temprature: 0\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigUnknownKey);
  EXPECT_NE(s.message().find("'vlm.temprature'"), std::string::npos) << s.message();
  EXPECT_EQ(o.model, "unchanged");
  // The key itself never goes in the file.
  s = ParseVlmOptions(std::string(kEndpoint) + "api_key: sk-secret\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigUnknownKey);
  EXPECT_EQ(s.message().find("sk-secret"), std::string::npos);
}

TEST(VlmOptions, BadValuesNameTheKey) {
  const struct {
    const char* yaml;
    const char* key;
  } cases[] = {
      {"model: x\n", "'vlm.endpoint'"},
      {"endpoint: ftp://host/v1\n", "'vlm.endpoint'"},
      {"endpoint: http://a b/v1\n", "'vlm.endpoint'"},
      {"endpoint: http://h/v1\ndialect: tgi\n", "'vlm.dialect'"},
      {"endpoint: http://h/v1\nlabel_style: emoji\n", "'vlm.label_style'"},
      {"endpoint: http://h/v1\ndecision: vote\n", "'vlm.decision'"},
      {"endpoint: http://h/v1\ntimeout_ms: 0\n", "'vlm.timeout_ms'"},
      {"endpoint: http://h/v1\nconnect_timeout_ms: 70000\n", "'vlm.connect_timeout_ms'"},
      {"endpoint: http://h/v1\nretries: 9\n", "'vlm.retries'"},
      {"endpoint: http://h/v1\nretries: '1'\n", "'vlm.retries'"},
      {"endpoint: http://h/v1\nbev_size: 8\n", "'vlm.bev_size'"},
      {"endpoint: http://h/v1\njpeg_quality: 101\n", "'vlm.jpeg_quality'"},
      {"endpoint: http://h/v1\nego_format: webp\n", "'vlm.ego_format'"},
      {"endpoint: http://h/v1\napi_key_env: 'NOT A NAME'\n", "'vlm.api_key_env'"},
      {"endpoint: http://h/v1\nsend_candidates: yes\n", "'vlm.send_candidates'"},
      {"endpoint: http://h/v1\nlog_level: verbose\n", "'vlm.log_level'"},
  };
  for (const auto& c : cases) {
    VlmOptions o;
    const Status s = ParseVlmOptions(c.yaml, &o);
    EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue) << c.yaml;
    EXPECT_NE(s.message().find(c.key), std::string::npos) << c.yaml << " -> " << s.message();
  }
}

TEST(VlmOptions, MalformedYamlAndNonMappingsAreRefused) {
  VlmOptions o;
  EXPECT_EQ(ParseVlmOptions("endpoint: [unclosed\n", &o).code(), StatusCode::kConfigParse);
  EXPECT_EQ(ParseVlmOptions("- a\n- b\n", &o).code(), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(ParseVlmOptions("", &o).code(), StatusCode::kConfigInvalidValue);  // no endpoint
}

TEST(VlmOptions, TheApiKeyComesFromTheNamedVariableOnly) {
  VlmOptions o;
  ASSERT_TRUE(ParseVlmOptions(std::string(kEndpoint) + "api_key_env: VLM_TEST_KEY\n", &o).ok());
  std::string key = "unchanged";
  unsetenv("VLM_TEST_KEY");
  Status s = ResolveApiKey(o, &key);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  EXPECT_NE(s.message().find("VLM_TEST_KEY"), std::string::npos);
  setenv("VLM_TEST_KEY", "sk-test", 1);
  ASSERT_TRUE(ResolveApiKey(o, &key).ok());
  EXPECT_EQ(key, "sk-test");
  unsetenv("VLM_TEST_KEY");
  o.api_key_env.clear();
  ASSERT_TRUE(ResolveApiKey(o, &key).ok());
  EXPECT_EQ(key, "");
}

}  // namespace
}  // namespace intentnav::vlm
