// The one table of ObjectNav goal categories against what depends on its order: the shipped
// learned model lists its categories in model.json (a goal's index is its embedding row), and
// the navigator accepts exactly these goals by default.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intentnav/target/objectnav_categories.h"
#include "intentnav/target/target_verifier.h"

namespace intentnav::target {
namespace {

TEST(ObjectNavCategories, MatchTheShippedModelInOrder) {
  const std::string path =
      std::string(INTENTNAV_CONFIG_DIR) + "/../models/intentnav_selector/model.json";
  std::ifstream in(path);
  ASSERT_TRUE(in.good()) << path;
  const nlohmann::json model = nlohmann::json::parse(in);
  EXPECT_EQ(model.at("categories").get<std::vector<std::string>>(), ObjectNavCategoryNames());
}

TEST(ObjectNavCategories, AreTheNavigatorsDefaultGoals) {
  EXPECT_EQ(TargetOptions{}.categories, ObjectNavCategoryNames());
  EXPECT_EQ(ObjectNavCategoryNames().size(), 21u);
}

TEST(ObjectNavCategories, Hm3dGoalsAreAmongThemOnceEach) {
  const std::vector<std::string> all = ObjectNavCategoryNames();
  std::vector<std::string> hm3d(kHm3dGoalCategories.begin(), kHm3dGoalCategories.end());
  for (const std::string& c : hm3d) EXPECT_EQ(std::count(all.begin(), all.end(), c), 1) << c;
  std::sort(hm3d.begin(), hm3d.end());
  EXPECT_EQ(std::adjacent_find(hm3d.begin(), hm3d.end()), hm3d.end());
}

}  // namespace
}  // namespace intentnav::target
