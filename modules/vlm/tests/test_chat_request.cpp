// The request a decision sends: the golden body (vllm, id tokens), each dialect's image
// markers and answer constraint, relabelled prompts, candidates without a frame, bad prompts.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "decision_fixture.h"
#include "intentnav/vlm/candidate_labels.h"
#include "intentnav/vlm/chat_request.h"
#include "intentnav/vlm/image_data_url.h"

namespace intentnav::vlm {
namespace {

using nlohmann::json;
using testing::MakeDecision;

VlmOptions Options(Dialect d, LabelStyle style = LabelStyle::kIdToken) {
  VlmOptions o;
  o.endpoint = "http://127.0.0.1:1/v1";
  o.dialect = d;
  o.label_style = style;
  o.bev_size = 0;
  o.send_candidates = d != Dialect::kOpenai;
  return o;
}

json Build(const VlmOptions& o, const DecisionInput& in, ChatRequest* r = nullptr) {
  ChatRequest local;
  ChatRequest* req = r != nullptr ? r : &local;
  const Status s = BuildChatRequest(o, in, req);
  EXPECT_TRUE(s.ok()) << s.message();
  return json::parse(req->body);
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Base64, Rfc4648Vectors) {
  const auto b = [](const char* s) {
    return Base64(reinterpret_cast<const unsigned char*>(s), std::strlen(s));
  };
  EXPECT_EQ(b(""), "");
  EXPECT_EQ(b("f"), "Zg==");
  EXPECT_EQ(b("fo"), "Zm8=");
  EXPECT_EQ(b("foo"), "Zm9v");
  EXPECT_EQ(b("foob"), "Zm9vYg==");
  EXPECT_EQ(b("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b("foobar"), "Zm9vYmFy");
}

// The whole body for the vllm dialect, against tests/golden/vllm_request.json. Set
// INTENTNAV_UPDATE_GOLDEN=1 to rewrite the file after an intended change, and review it.
TEST(ChatRequest, VllmBodyMatchesTheGoldenFile) {
  const std::string path = std::string(INTENTNAV_VLM_TEST_DIR) + "/golden/vllm_request.json";
  const json body = Build(Options(Dialect::kVllm), MakeDecision(3));
  if (std::getenv("INTENTNAV_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(path) << body.dump(2) << "\n";
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(body, json::parse(text.str())) << body.dump(2);
}

TEST(ChatRequest, ACachedUrlStandsForThePixels) {
  const VlmOptions o = Options(Dialect::kVllm);
  DecisionInput in = MakeDecision(3);
  ChatRequest first;
  const json a = Build(o, in, &first);
  ASSERT_FALSE(first.encoded[0].empty());
  EXPECT_TRUE(first.encoded[1].empty());  // candidate 1 has no frame
  in.candidates[0].image_url = first.encoded[0];
  in.candidates[0].image = cv::Mat();  // the host passed no pixels
  ChatRequest second;
  EXPECT_EQ(Build(o, in, &second), a);
  EXPECT_TRUE(second.encoded[0].empty());  // nothing encoded again
}

TEST(ChatRequest, MemoryFramesGoAsPngWhenAsked) {
  VlmOptions o = Options(Dialect::kVllm);
  o.ego_format = ImageFormat::kPng;
  ChatRequest r;
  const json body = Build(o, MakeDecision(3), &r);
  const json& content = body["messages"][0]["content"];
  ASSERT_EQ(content.size(), 4u);
  for (std::size_t i = 1; i < content.size(); ++i)
    EXPECT_EQ(content[i]["image_url"]["url"].get<std::string>().rfind("data:image/png;base64,", 0),
              0u)
        << i;
  // The PNG signature, base64-encoded: "\x89PNG\r\n\x1a\n" starts "iVBORw0KGgo".
  EXPECT_EQ(content[2]["image_url"]["url"].get<std::string>().substr(22, 11), "iVBORw0KGgo");
}

TEST(ChatRequest, VllmPutsImageMarkersInOneTextPartAndConstrainsTheChoice) {
  ChatRequest r;
  const json body = Build(Options(Dialect::kVllm), MakeDecision(3), &r);
  const json& content = body["messages"][0]["content"];
  ASSERT_EQ(content.size(), 1u + 3u);  // text, BEV, two frames (candidate 1 has none)
  EXPECT_EQ(content[0]["type"], "text");
  const std::string text = content[0]["text"];
  EXPECT_EQ(Count(text, "<image>"), 3u);
  EXPECT_EQ(Count(text, "(no image)"), 1u);
  EXPECT_EQ(Count(text, "<image_bev>"), 0u);
  EXPECT_EQ(Count(text, "<image_ego>"), 1u);  // the description line's, fixed text
  EXPECT_EQ(content[1]["image_url"]["url"].get<std::string>().rfind("data:image/png;base64,", 0),
            0u);
  EXPECT_EQ(content[2]["image_url"]["url"].get<std::string>().rfind("data:image/jpeg;base64,", 0),
            0u);
  EXPECT_EQ(body["structured_outputs"]["choice"], json({"<id_0>", "<id_1>", "<id_2>"}));
  EXPECT_EQ(r.labels, (std::vector<std::string>{"<id_0>", "<id_1>", "<id_2>"}));
  EXPECT_EQ(r.images, 3);
  EXPECT_EQ(body["temperature"], 0);
  EXPECT_TRUE(body["logprobs"].get<bool>());
  EXPECT_EQ(body["top_logprobs"], 20);
  EXPECT_EQ(body["intentnav_candidates"].size(), 3u);
  EXPECT_FALSE(body["intentnav_candidates"][1]["has_image"].get<bool>());
  EXPECT_TRUE(body["intentnav_candidates"][0]["trajectory_distance"].is_null());  // NaN
  EXPECT_EQ(body["intentnav_state"]["goal"], "chair");
}

TEST(ChatRequest, EachDialectHasItsMarkersAndConstraint) {
  const DecisionInput in = MakeDecision(2);
  {
    const json b = Build(Options(Dialect::kVllmGuided), in);
    EXPECT_EQ(b["guided_choice"], json({"<id_0>", "<id_1>"}));
    EXPECT_FALSE(b.contains("structured_outputs"));
  }
  {
    const json b = Build(Options(Dialect::kLmdeploy), in);
    EXPECT_EQ(b["response_format"]["type"], "regex_schema");
    EXPECT_EQ(b["response_format"]["regex_schema"], "(<id_0>|<id_1>)");
    const json& c = b["messages"][0]["content"];
    EXPECT_EQ(Count(c[0]["text"], "<IMAGE_TOKEN>"), 3u);  // all text in the first part
    EXPECT_EQ(c.size(), 4u);
  }
  {
    const json b = Build(Options(Dialect::kLlamacpp), in);
    EXPECT_EQ(b["grammar"], "root ::= \"<id_0>\" | \"<id_1>\"");
    const json& c = b["messages"][0]["content"];
    ASSERT_EQ(c.size(), 7u);  // text, image, text, image, text, image, text
    for (std::size_t i = 0; i < c.size(); ++i)
      EXPECT_EQ(c[i]["type"], i % 2 == 0 ? "text" : "image_url") << i;
    std::string text;
    for (std::size_t i = 0; i < c.size(); i += 2) text += c[i]["text"].get<std::string>();
    EXPECT_EQ(Count(text, "<image"), 1u);  // only the description line's <image_ego>
    EXPECT_EQ(Count(text, "(no image)"), 0u);
  }
  {
    const json b = Build(Options(Dialect::kSglang), in);
    EXPECT_EQ(b["regex"], "(<id_0>|<id_1>)");
    const json& c = b["messages"][0]["content"];
    ASSERT_EQ(c.size(), 4u);  // images first, the text last
    EXPECT_EQ(c[3]["type"], "text");
    const std::string text = c[3]["text"];
    EXPECT_NE(text.find("BEV grid map Image-1 showing"), std::string::npos);
    EXPECT_NE(text.find("Frontier view Image-2 <e_cand>"), std::string::npos);
  }
  {
    const json b = Build(Options(Dialect::kOpenai), in);
    const json& schema = b["response_format"]["json_schema"]["schema"];
    EXPECT_EQ(schema["properties"]["candidate"]["enum"], json({"<id_0>", "<id_1>"}));
    EXPECT_FALSE(b.contains("intentnav_candidates"));
    EXPECT_EQ(b["messages"][0]["content"].size(), 7u);
  }
}

TEST(ChatRequest, LetterLabelsReplaceTheIdTokensAndTheInstruction) {
  ChatRequest r;
  const json b = Build(Options(Dialect::kVllm, LabelStyle::kLetter), MakeDecision(3), &r);
  const std::string text = b["messages"][0]["content"][0]["text"];
  EXPECT_EQ(Count(text, "<id_"), 0u);
  EXPECT_NE(text.find("id_token=B type=frontier"), std::string::npos);
  EXPECT_NE(text.find("Output only its id_token, one of: A, B, C."), std::string::npos);
  EXPECT_EQ(b["structured_outputs"]["choice"], json({"A", "B", "C"}));
  EXPECT_EQ(CandidateLabels(LabelStyle::kLetter, 32).back(), "f");
  EXPECT_EQ(CandidateLabels(LabelStyle::kNumber, 12).back(), "11");
}

TEST(ChatRequest, ImagesAreResizedToTheConfiguredSquare) {
  std::string url;
  ASSERT_TRUE(
      ImageDataUrl(cv::Mat(120, 160, CV_8UC3, cv::Scalar(1, 2, 3)), ImageFormat::kPng, 32, 90, &url)
          .ok());
  // PNG IHDR: width and height, big-endian, at bytes 16..23 of the file.
  const std::string b64 = url.substr(url.find(',') + 1, 32);
  const std::string expected = Base64(
      reinterpret_cast<const unsigned char*>("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x20\0\0\0\x20"),
      24);
  EXPECT_EQ(b64, expected.substr(0, 32));
}

TEST(ChatRequest, PromptsWithoutTheAppendixGLayoutAreRefused) {
  const VlmOptions o = Options(Dialect::kVllm);
  ChatRequest r;
  r.body = "unchanged";
  DecisionInput in = MakeDecision(2);
  in.prompt = "Pick one.";
  EXPECT_EQ(BuildChatRequest(o, in, &r).code(), StatusCode::kInvalidArgument);
  in = MakeDecision(2);
  in.candidates.push_back(in.candidates.back());  // three candidates, two blocks
  EXPECT_EQ(BuildChatRequest(o, in, &r).code(), StatusCode::kInvalidArgument);
  in = MakeDecision(2);
  in.candidates.clear();
  EXPECT_EQ(BuildChatRequest(o, in, &r).code(), StatusCode::kInvalidArgument);
  in = MakeDecision(2);
  in.bev = cv::Mat();
  EXPECT_EQ(BuildChatRequest(o, in, &r).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.body, "unchanged");
}

}  // namespace
}  // namespace intentnav::vlm
