#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_render.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::sim {
namespace {

constexpr uint32_t kNumSeeds = 50;

bool Overlap2d(const Eigen::Vector2d& amin, const Eigen::Vector2d& amax,
               const Eigen::Vector2d& bmin, const Eigen::Vector2d& bmax) {
  constexpr double kEps = 1e-9;
  return amin.x() < bmax.x() - kEps && bmin.x() < amax.x() - kEps && amin.y() < bmax.y() - kEps &&
         bmin.y() < amax.y() - kEps;
}

const std::vector<House>& Houses() {
  static const std::vector<House> houses = [] {
    std::vector<House> h;
    for (uint32_t s = 0; s < kNumSeeds; ++s) h.push_back(GenerateHouse(s * 7919u + 3u));
    return h;
  }();
  return houses;
}

TEST(HouseGenerator, SameSeedGivesIdenticalHouse) {
  for (uint32_t seed : {0u, 7u, 123456u, 200199u}) {
    const House a = GenerateHouse(seed), b = GenerateHouse(seed);
    ASSERT_EQ(a.rooms.size(), b.rooms.size());
    EXPECT_EQ(a.cell_room, b.cell_room);
    EXPECT_EQ(a.cell_size, b.cell_size);
    ASSERT_EQ(a.doors.size(), b.doors.size());
    for (size_t k = 0; k < a.doors.size(); ++k) {
      EXPECT_EQ(a.doors[k].centre, b.doors[k].centre);
      EXPECT_EQ(a.doors[k].width, b.doors[k].width);
    }
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (size_t k = 0; k < a.objects.size(); ++k) {
      EXPECT_EQ(a.objects[k].category, b.objects[k].category);
      EXPECT_EQ(a.objects[k].min, b.objects[k].min);
      EXPECT_EQ(a.objects[k].max, b.objects[k].max);
    }
    ASSERT_EQ(a.scene.boxes().size(), b.scene.boxes().size());
    for (size_t k = 0; k < a.scene.boxes().size(); ++k) {
      EXPECT_EQ(a.scene.boxes()[k].min, b.scene.boxes()[k].min);
      EXPECT_EQ(a.scene.boxes()[k].max, b.scene.boxes()[k].max);
    }
  }
  EXPECT_NE(GenerateHouse(1).cell_room, GenerateHouse(2).cell_room);
}

TEST(HouseGenerator, RoomCountAreaAndTypes) {
  for (const House& h : Houses()) {
    SCOPED_TRACE(h.seed);
    EXPECT_GE(h.rooms.size(), 4u);
    EXPECT_LE(h.rooms.size(), 10u);
    EXPECT_GE(h.total_area, 50.0);
    EXPECT_LE(h.total_area, 250.0);
    EXPECT_GE(h.cell_size, 1.6 - 1e-9);
    EXPECT_LE(h.cell_size, 2.2 + 1e-9);
    int living = 0, kitchen = 0;
    double sum = 0.0;
    for (const Room& r : h.rooms) {
      living += r.type == RoomType::kLivingRoom;
      kitchen += r.type == RoomType::kKitchen;
      EXPECT_FALSE(r.cells.empty());
      sum += r.area;
    }
    EXPECT_GE(living, 1);
    EXPECT_GE(kitchen, 1);
    EXPECT_NEAR(sum, h.total_area, 1e-6);
  }
}

TEST(HouseGenerator, DoorsConnectAllRoomsAndFollowRules) {
  for (const House& h : Houses()) {
    SCOPED_TRACE(h.seed);
    const size_t n = h.rooms.size();
    std::vector<std::vector<int32_t>> adj(n);
    int exterior = 0;
    for (const Door& d : h.doors) {
      EXPECT_GE(d.width, 0.9);
      if (d.room_b < 0 || d.room_a < 0) {
        ++exterior;
        continue;
      }
      adj[d.room_a].push_back(d.room_b);
      adj[d.room_b].push_back(d.room_a);
      for (int32_t bath : {d.room_a, d.room_b}) {
        if (h.rooms[bath].type != RoomType::kBathroom) continue;
        const RoomType other = h.rooms[bath == d.room_a ? d.room_b : d.room_a].type;
        EXPECT_TRUE(other == RoomType::kHallway || other == RoomType::kBedroom)
            << RoomTypeName(other);
      }
    }
    EXPECT_GE(exterior, 1);
    std::vector<bool> seen(n, false);
    std::queue<int32_t> q;
    q.push(0);
    seen[0] = true;
    while (!q.empty()) {
      const int32_t a = q.front();
      q.pop();
      for (int32_t b : adj[a]) {
        if (!seen[b]) seen[b] = true, q.push(b);
      }
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), true), static_cast<long>(n));
  }
}

// Rasterises the obstacle band (boxes with z_min < 1.5 m) at 0.05 m, erodes the free space by
// a 0.18 m disc agent and checks that one connected component reaches into every room.
TEST(HouseGenerator, DiscAgentReachesEveryRoom) {
  constexpr double kRes = 0.05, kAgent = 0.18;
  for (const House& h : Houses()) {
    SCOPED_TRACE(h.seed);
    const Eigen::Vector2d o = h.bounds_min;
    const int32_t nx = static_cast<int32_t>(std::ceil((h.bounds_max.x() - o.x()) / kRes));
    const int32_t ny = static_cast<int32_t>(std::ceil((h.bounds_max.y() - o.y()) / kRes));
    std::vector<uint8_t> occ(static_cast<size_t>(nx * ny), 0);
    std::vector<int32_t> room(static_cast<size_t>(nx * ny), -1);
    for (int32_t v = 0; v < ny; ++v) {
      for (int32_t u = 0; u < nx; ++u) {
        const Eigen::Vector2d p(o.x() + (u + 0.5) * kRes, o.y() + (v + 0.5) * kRes);
        room[v * nx + u] = h.RoomAt(p);
        if (room[v * nx + u] < 0) occ[v * nx + u] = 1;  // outside the interior
      }
    }
    for (const Box& b : h.scene.boxes()) {
      if (b.min.z() >= 1.5) continue;
      const int32_t u0 =
          std::max(0, static_cast<int32_t>(std::floor((b.min.x() - o.x()) / kRes - 0.5)));
      const int32_t u1 =
          std::min(nx - 1, static_cast<int32_t>(std::ceil((b.max.x() - o.x()) / kRes - 0.5)));
      const int32_t v0 =
          std::max(0, static_cast<int32_t>(std::floor((b.min.y() - o.y()) / kRes - 0.5)));
      const int32_t v1 =
          std::min(ny - 1, static_cast<int32_t>(std::ceil((b.max.y() - o.y()) / kRes - 0.5)));
      for (int32_t v = v0; v <= v1; ++v) {
        for (int32_t u = u0; u <= u1; ++u) {
          const double x = o.x() + (u + 0.5) * kRes, y = o.y() + (v + 0.5) * kRes;
          if (x >= b.min.x() && x <= b.max.x() && y >= b.min.y() && y <= b.max.y())
            occ[v * nx + u] = 1;
        }
      }
    }
    // Erosion of the free space = dilation of the occupied cells by the agent disc.
    const int32_t r = static_cast<int32_t>(std::ceil(kAgent / kRes));
    std::vector<uint8_t> blocked(occ.size(), 0);
    for (int32_t v = 0; v < ny; ++v) {
      for (int32_t u = 0; u < nx; ++u) {
        if (!occ[v * nx + u]) continue;
        for (int32_t dv = -r; dv <= r; ++dv) {
          for (int32_t du = -r; du <= r; ++du) {
            if ((du * du + dv * dv) * kRes * kRes > kAgent * kAgent) continue;
            const int32_t uu = u + du, vv = v + dv;
            if (uu >= 0 && vv >= 0 && uu < nx && vv < ny) blocked[vv * nx + uu] = 1;
          }
        }
      }
    }
    std::vector<int32_t> label(occ.size(), -1);
    std::vector<int32_t> sizes;
    for (size_t s = 0; s < occ.size(); ++s) {
      if (blocked[s] || label[s] >= 0) continue;
      const int32_t id = static_cast<int32_t>(sizes.size());
      sizes.push_back(0);
      std::vector<int32_t> stack{static_cast<int32_t>(s)};
      label[s] = id;
      while (!stack.empty()) {
        const int32_t c = stack.back();
        stack.pop_back();
        ++sizes[id];
        const int32_t u = c % nx, v = c / nx;
        const int32_t nb[4][2] = {{u + 1, v}, {u - 1, v}, {u, v + 1}, {u, v - 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
          const int32_t k = q[1] * nx + q[0];
          if (!blocked[k] && label[k] < 0) label[k] = id, stack.push_back(k);
        }
      }
    }
    ASSERT_FALSE(sizes.empty());
    const int32_t main_id =
        static_cast<int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    std::vector<bool> reached(h.rooms.size(), false);
    for (size_t s = 0; s < occ.size(); ++s) {
      if (label[s] == main_id && room[s] >= 0) reached[room[s]] = true;
    }
    for (size_t k = 0; k < h.rooms.size(); ++k) {
      EXPECT_TRUE(reached[k]) << "room " << k << " " << RoomTypeName(h.rooms[k].type);
    }
  }
}

TEST(HouseGenerator, ObjectsDoNotOverlapEachOtherOrWalls) {
  for (const House& h : Houses()) {
    SCOPED_TRACE(h.seed);
    std::set<int32_t> ids;
    for (size_t a = 0; a < h.objects.size(); ++a) {
      const PlacedObject& oa = h.objects[a];
      EXPECT_TRUE(ids.insert(oa.instance_id).second);
      EXPECT_LT(oa.z_min, oa.z_max);
      EXPECT_EQ(h.RoomAt(0.5 * (oa.min + oa.max)), oa.room) << oa.category;
      for (size_t b = a + 1; b < h.objects.size(); ++b) {
        const PlacedObject& ob = h.objects[b];
        const bool z = oa.z_min < ob.z_max - 1e-9 && ob.z_min < oa.z_max - 1e-9;
        EXPECT_FALSE(z && Overlap2d(oa.min, oa.max, ob.min, ob.max))
            << oa.category << " vs " << ob.category;
      }
      for (const Box& w : h.scene.boxes()) {
        if (w.label != "wall") continue;
        EXPECT_FALSE(Overlap2d(oa.min, oa.max, w.min.head<2>(), w.max.head<2>()))
            << oa.category << " overlaps a wall";
      }
    }
  }
}

TEST(HouseGenerator, DoorClearanceIsFree) {
  for (const House& h : Houses()) {
    SCOPED_TRACE(h.seed);
    for (const Door& d : h.doors) {
      const Eigen::Vector2d half = d.wall_along_y ? Eigen::Vector2d(0.5, 0.5 * d.width)
                                                  : Eigen::Vector2d(0.5 * d.width, 0.5);
      for (const PlacedObject& o : h.objects) {
        if (o.z_min >= 1.5) continue;
        EXPECT_FALSE(Overlap2d(o.min, o.max, d.centre - half, d.centre + half)) << o.category;
      }
    }
  }
}

TEST(HouseGenerator, ObjectsFollowRoomPriorsAndCoverHm3dCategories) {
  std::set<std::string> seen;
  for (const House& h : Houses()) {
    for (const PlacedObject& o : h.objects) {
      EXPECT_GT(ObjectRoomPrior(o.category, h.rooms[o.room].type), 0)
          << o.category << " in " << RoomTypeName(h.rooms[o.room].type);
      EXPECT_NE(
          std::find(HouseObjectCategories().begin(), HouseObjectCategories().end(), o.category),
          HouseObjectCategories().end());
      seen.insert(o.category);
    }
  }
  for (const char* c : target::kHm3dGoalCategories) {
    EXPECT_TRUE(seen.count(c)) << c;
  }
  EXPECT_GE(seen.size(), 15u);
}

// Semantic category ids are indices into this list: the ObjectNav goals in the table's order,
// then the two categories only the houses have.
TEST(HouseGenerator, CategoriesAreTheObjectNavTableThenFridgeAndDesk) {
  std::vector<std::string> want = target::ObjectNavCategoryNames();
  want.push_back("fridge");
  want.push_back("desk");
  EXPECT_EQ(HouseObjectCategories(), want);
}

TEST(HouseGenerator, SeedSplitsAreDisjoint) {
  EXPECT_LE(kTrainSeedEnd, kValSeedBegin);
  EXPECT_LE(kValSeedEnd, kTestSeedBegin);
  EXPECT_EQ(SplitOfSeed(0), SeedSplit::kTrain);
  EXPECT_EQ(SplitOfSeed(99999), SeedSplit::kTrain);
  EXPECT_EQ(SplitOfSeed(100000), SeedSplit::kVal);
  EXPECT_EQ(SplitOfSeed(100099), SeedSplit::kVal);
  EXPECT_EQ(SplitOfSeed(100100), SeedSplit::kNone);
  EXPECT_EQ(SplitOfSeed(199999), SeedSplit::kNone);
  EXPECT_EQ(SplitOfSeed(200000), SeedSplit::kTest);
  EXPECT_EQ(SplitOfSeed(200199), SeedSplit::kTest);
  EXPECT_EQ(SplitOfSeed(200200), SeedSplit::kNone);
  for (uint32_t s = 0; s < 300000; s += 37) {
    const int in = (s >= kTrainSeedBegin && s < kTrainSeedEnd) +
                   (s >= kValSeedBegin && s < kValSeedEnd) +
                   (s >= kTestSeedBegin && s < kTestSeedEnd);
    EXPECT_LE(in, 1);
  }
}

TEST(HouseRender, DrawsAnImage) {
  const House h = GenerateHouse(7);
  const cv::Mat img = RenderHouseTopDown(h, 0.05);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_GT(img.cols, static_cast<int>((h.bounds_max.x() - h.bounds_min.x()) / 0.05));
  // Some wall pixels are black.
  cv::Mat gray;
  cv::extractChannel(img, gray, 0);
  EXPECT_GT(cv::countNonZero(gray == 0), 100);
}

}  // namespace
}  // namespace intentnav::sim

namespace intentnav::sim {
namespace {

// Golden summary of a few houses: the same on every compiler and standard library (a draw
// whose order depended on argument evaluation once made gcc and clang build different
// houses). CI builds with both, so a platform-dependent draw fails one of them.
TEST(HouseGenerator, GoldenAcrossCompilers) {
  struct Golden {
    uint32_t seed;
    std::size_t boxes, objects, rooms;
    double coordinate_sum;
  };
  const Golden golden[] = {{7u, 186, 50, 9, 6966.084856541},
                           {100003u, 129, 35, 7, 4965.962690733},
                           {100020u, 93, 27, 4, 3260.429889016},
                           {200000u, 98, 33, 6, 3162.593289070}};
  for (const Golden& g : golden) {
    const House h = GenerateHouse(g.seed);
    double sum = 0.0;
    for (const Box& b : h.scene.boxes()) sum += b.min.sum() + 2.0 * b.max.sum();
    EXPECT_EQ(h.scene.boxes().size(), g.boxes) << g.seed;
    EXPECT_EQ(h.objects.size(), g.objects) << g.seed;
    EXPECT_EQ(h.rooms.size(), g.rooms) << g.seed;
    EXPECT_NEAR(sum, g.coordinate_sum, 1e-6) << g.seed;
  }
}

}  // namespace
}  // namespace intentnav::sim
