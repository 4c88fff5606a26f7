// Reading the server's answer: each refused shape with its fault, JSON-schema answers, and
// the restricted softmax against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "intentnav/vlm/chat_response.h"

namespace intentnav::vlm {
namespace {

using nlohmann::json;

const std::vector<std::string> kIds = {"<id_0>", "<id_1>", "<id_2>"};

std::string Answer(const json& content, const json& extra_choice = json::object()) {
  json choice = {{"index", 0},
                 {"message", {{"role", "assistant"}, {"content", content}}},
                 {"finish_reason", "stop"}};
  choice.update(extra_choice);
  return json({{"choices", {choice}}}).dump();
}

AnswerFault FaultOf(const std::string& body, const std::vector<std::string>& labels = kIds) {
  ChatAnswer a;
  a.chosen = 7;
  AnswerFault f = AnswerFault::kNone;
  const Status s = ParseChatResponse(body, labels, &a, &f);
  EXPECT_EQ(s.ok(), f == AnswerFault::kNone);
  if (!s.ok()) {
    EXPECT_EQ(s.code(), StatusCode::kSelectorFailed);
    EXPECT_EQ(a.chosen, 7);  // unchanged
    EXPECT_LT(s.message().size(), 200u);
  }
  return f;
}

TEST(ChatResponse, TheAnswerNamesACandidate) {
  ChatAnswer a;
  AnswerFault f;
  ASSERT_TRUE(ParseChatResponse(Answer(" <id_2>\n"), kIds, &a, &f).ok());
  EXPECT_EQ(a.chosen, 2);
  EXPECT_TRUE(a.softmax.empty());  // no logprobs
}

TEST(ChatResponse, RefusedAnswersSayWhy) {
  EXPECT_EQ(FaultOf("not json"), AnswerFault::kMalformed);
  EXPECT_EQ(FaultOf("[1, 2]"), AnswerFault::kMalformed);
  EXPECT_EQ(FaultOf("{\"choices\": []}"), AnswerFault::kMalformed);
  EXPECT_EQ(FaultOf("{\"choices\": [{\"text\": \"<id_0>\"}]}"), AnswerFault::kMalformed);
  EXPECT_EQ(FaultOf(Answer(42)), AnswerFault::kMalformed);
  EXPECT_EQ(FaultOf("{\"error\": {\"message\": \"model not loaded\"}}"), AnswerFault::kServerError);
  EXPECT_EQ(FaultOf(Answer("")), AnswerFault::kEmpty);
  EXPECT_EQ(FaultOf(Answer(nullptr)), AnswerFault::kEmpty);
  EXPECT_EQ(FaultOf(Answer(nullptr, {{"message", {{"content", nullptr}, {"refusal", "no"}}}})),
            AnswerFault::kRefusal);
  EXPECT_EQ(FaultOf(Answer("<id_0>", {{"finish_reason", "content_filter"}})),
            AnswerFault::kRefusal);
  EXPECT_EQ(FaultOf(Answer("<id_3>")), AnswerFault::kUnknownLabel);  // not active
  EXPECT_EQ(FaultOf(Answer("I choose <id_1>")), AnswerFault::kUnknownLabel);
  EXPECT_EQ(FaultOf(Answer("{\"other\": 1}")), AnswerFault::kUnknownLabel);
}

TEST(ChatResponse, UnknownLabelsAreQuotedShortAndEscaped) {
  ChatAnswer a;
  AnswerFault f;
  const Status s = ParseChatResponse(Answer(std::string(500, 'x') + "\x01"), kIds, &a, &f);
  EXPECT_EQ(f, AnswerFault::kUnknownLabel);
  EXPECT_EQ(s.message().find(std::string(100, 'x')), std::string::npos);
}

TEST(ChatResponse, JsonSchemaAnswersAreUnwrapped) {
  const std::vector<std::string> letters = {"A", "B", "a"};
  ChatAnswer a;
  AnswerFault f;
  ASSERT_TRUE(ParseChatResponse(Answer("{\"candidate\": \"a\"}"), letters, &a, &f).ok());
  EXPECT_EQ(a.chosen, 2);
  ASSERT_TRUE(ParseChatResponse(Answer("\"B\""), letters, &a, &f).ok());
  EXPECT_EQ(a.chosen, 1);
}

json Token(const std::string& t, double lp,
           const std::vector<std::pair<std::string, double>>& top) {
  json alts = json::array();
  for (const auto& [tok, v] : top) alts.push_back({{"token", tok}, {"logprob", v}});
  return {{"token", t}, {"logprob", lp}, {"top_logprobs", alts}};
}

TEST(ChatResponse, SingleTokenLabelsGiveTheRestrictedSoftmax) {
  // p(A) = 0.5, p(B) = 0.2, p(C) = 0.1 and 0.2 on a token that is no label: restricted to the
  // labels, 0.5 : 0.2 : 0.1 -> 0.625, 0.25, 0.125.
  const std::vector<std::string> labels = {"A", "B", "C"};
  const json lp = {{"content",
                    {Token("A", std::log(0.5),
                           {{"A", std::log(0.5)},
                            {"zzz", std::log(0.2)},
                            {"B", std::log(0.2)},
                            {"C", std::log(0.1)}})}}};
  ChatAnswer a;
  AnswerFault f;
  ASSERT_TRUE(ParseChatResponse(Answer("A", {{"logprobs", lp}}), labels, &a, &f).ok());
  ASSERT_EQ(a.softmax.size(), 3u);
  EXPECT_NEAR(a.softmax[0], 0.625, 1e-12);
  EXPECT_NEAR(a.softmax[1], 0.25, 1e-12);
  EXPECT_NEAR(a.softmax[2], 0.125, 1e-12);
}

TEST(ChatResponse, MultiTokenIdLabelsAreScoredAtTheTokenThatDecides) {
  // "<id_1>" as a stock tokenizer writes it: "<", "id", "_", "1", ">"; only the digit tells
  // the labels apart. Label 2 is missing from the top list: probability 0.
  const json lp = {{"content",
                    {Token("<", -0.01, {}), Token("id", -0.01, {}), Token("_", -0.01, {}),
                     Token("1", std::log(0.6), {{"1", std::log(0.6)}, {"0", std::log(0.2)}}),
                     Token(">", -0.001, {})}}};
  ChatAnswer a;
  AnswerFault f;
  ASSERT_TRUE(ParseChatResponse(Answer("<id_1>", {{"logprobs", lp}}), kIds, &a, &f).ok());
  EXPECT_EQ(a.chosen, 1);
  ASSERT_EQ(a.softmax.size(), 3u);
  EXPECT_NEAR(a.softmax[0], 0.25, 1e-12);
  EXPECT_NEAR(a.softmax[1], 0.75, 1e-12);
  EXPECT_EQ(a.softmax[2], 0.0);
}

TEST(ChatResponse, AmbiguousTokensGiveNoSoftmax) {
  // Number labels 0..11: the token "1" starts "1", "10" and "11", so it names no one label.
  std::vector<std::string> labels;
  for (int k = 0; k < 12; ++k) labels.push_back(std::to_string(k));
  const json lp = {{"content", {Token("1", std::log(0.7), {{"2", std::log(0.3)}})}}};
  ChatAnswer a;
  AnswerFault f;
  ASSERT_TRUE(ParseChatResponse(Answer("1", {{"logprobs", lp}}), labels, &a, &f).ok());
  EXPECT_EQ(a.chosen, 1);
  EXPECT_TRUE(a.softmax.empty());
}

TEST(ChatResponse, OneCandidateIsCertain) {
  ChatAnswer a;
  AnswerFault f;
  ASSERT_TRUE(ParseChatResponse(Answer("<id_0>"), {"<id_0>"}, &a, &f).ok());
  EXPECT_EQ(a.softmax, std::vector<double>{1.0});
}

}  // namespace
}  // namespace intentnav::vlm
