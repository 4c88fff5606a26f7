// The data-URL cache: least recently used out, lookups refresh, capacity 0 keeps nothing.
#include <gtest/gtest.h>

#include "intentnav/vlm/image_url_cache.h"

namespace intentnav::vlm {
namespace {

TEST(ImageUrlCache, DropsTheLeastRecentlyUsed) {
  ImageUrlCache c(2);
  c.Insert(1, "a");
  c.Insert(2, "b");
  std::string url;
  ASSERT_TRUE(c.Find(1, &url));  // 1 is now the most recent
  EXPECT_EQ(url, "a");
  c.Insert(3, "c");  // drops 2
  EXPECT_TRUE(c.Contains(1));
  EXPECT_FALSE(c.Contains(2));
  EXPECT_TRUE(c.Contains(3));
  c.Insert(1, "a2");  // replaces, no growth
  EXPECT_EQ(c.size(), 2u);
  ASSERT_TRUE(c.Find(1, &url));
  EXPECT_EQ(url, "a2");
  EXPECT_FALSE(c.Find(2, &url));
}

TEST(ImageUrlCache, CapacityZeroKeepsNothing) {
  ImageUrlCache c(0);
  c.Insert(1, "a");
  EXPECT_FALSE(c.Contains(1));
  EXPECT_EQ(c.size(), 0u);
}

}  // namespace
}  // namespace intentnav::vlm
