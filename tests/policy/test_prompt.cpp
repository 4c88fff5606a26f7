#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "intentnav/candidates/geometry_feature.h"
#include "intentnav/policy/prompt.h"

namespace intentnav::policy {
namespace {

std::string ReadGolden(const std::string& name) {
  std::ifstream in(std::string(INTENTNAV_TEST_DATA_DIR) + "/policy/golden/" + name,
                   std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Prompt, ReproducesThePapersAssembledExampleByteForByte) {
  // Paper appendix G: three frontiers and one target, goal tv_monitor. The golden file is
  // the LaTeX example with only the escapes removed.
  PromptInput in;
  in.goal = "tv_monitor";
  in.agent_row = 224;
  in.agent_col = 224;
  in.agent_yaw_deg = 90.0;
  in.candidates = {{CandidateType::kFrontier, 180, 200, 10},
                   {CandidateType::kFrontier, 220, 280, 11},
                   {CandidateType::kFrontier, 150, 160, 12},
                   {CandidateType::kTarget, 228, 232, 13}};
  Prompt p;
  ASSERT_TRUE(BuildPrompt(in, &p).ok());
  const std::string golden = ReadGolden("paper_prompt_example.txt");
  ASSERT_FALSE(golden.empty());
  EXPECT_EQ(p.text, golden);
  // BEV first, then one image per candidate in candidate order.
  ASSERT_EQ(p.images.size(), 5u);
  EXPECT_EQ(p.images[0].kind, ImageKind::kBev);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(p.images[k + 1].kind, ImageKind::kEgo);
    EXPECT_EQ(p.images[k + 1].candidate, k);
    EXPECT_EQ(p.images[k + 1].image, 10 + k);
  }
}

TEST(Prompt, IdTokensAndBadInput) {
  EXPECT_EQ(IdToken(31), "<id_31>");
  int k = -1;
  ASSERT_TRUE(ParseIdToken("<id_3>", 4, &k).ok());
  EXPECT_EQ(k, 3);
  EXPECT_EQ(ParseIdToken("<id_4>", 4, &k).code(), StatusCode::kIndexOutOfRange);
  EXPECT_EQ(ParseIdToken("<id_03>", 4, &k).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseIdToken("<id_3> ", 4, &k).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ParseIdToken("id_3", 4, &k).code(), StatusCode::kInvalidArgument);
  PromptInput in;
  Prompt p;
  EXPECT_EQ(BuildPrompt(in, &p).code(), StatusCode::kInvalidArgument);  // empty goal
  in.goal = "chair**";
  EXPECT_EQ(BuildPrompt(in, &p).code(), StatusCode::kInvalidArgument);
  in.goal = "chair";
  in.candidates.resize(33);
  EXPECT_EQ(BuildPrompt(in, &p).code(), StatusCode::kInvalidArgument);
  in.candidates.resize(32);
  ASSERT_TRUE(BuildPrompt(in, &p).ok());
  EXPECT_NE(p.text.find("<id_31>"), std::string::npos);
  in.agent_yaw_deg = NAN;
  EXPECT_EQ(BuildPrompt(in, &p).code(), StatusCode::kNonFinite);
}

TEST(GeometryFeature, DistanceAndBearingRelativeToTheHeading) {
  candidates::GeometryFeature f;
  // Agent at the crop centre heading north (+y, yaw 90 deg); a candidate 112 px north (row
  // smaller) is straight ahead at a quarter of the crop width.
  ASSERT_TRUE(candidates::ComputeGeometryFeature({112, 224}, {224, 224}, M_PI / 2, 448, &f).ok());
  EXPECT_NEAR(f[0], 0.25, 1e-12);
  EXPECT_NEAR(f[1], 0.0, 1e-12);
  EXPECT_NEAR(f[2], 1.0, 1e-12);
  // A candidate due east is 90 deg to the right: theta_rel = -90 deg.
  ASSERT_TRUE(candidates::ComputeGeometryFeature({224, 324}, {224, 224}, M_PI / 2, 448, &f).ok());
  EXPECT_NEAR(f[1], -1.0, 1e-12);
  EXPECT_NEAR(f[2], 0.0, 1e-12);
  // Behind, across the wrap: heading 170 deg, candidate at bearing -170 deg -> +20 deg.
  const double b = -170.0 * M_PI / 180.0;
  ASSERT_TRUE(candidates::ComputeGeometryFeature({224 - 100 * std::sin(b), 224 + 100 * std::cos(b)},
                                                 {224, 224}, 170.0 * M_PI / 180.0, 448, &f)
                  .ok());
  EXPECT_NEAR(std::atan2(f[1], f[2]), 20.0 * M_PI / 180.0, 1e-9);
  EXPECT_EQ(candidates::ComputeGeometryFeature({0, 0}, {0, 0}, 0, 0, &f).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(candidates::ComputeGeometryFeature({NAN, 0}, {0, 0}, 0, 448, &f).code(),
            StatusCode::kNonFinite);
}

}  // namespace
}  // namespace intentnav::policy
