// GenerateHouse: the layout and room types (house_layout.cpp), the door graph, walls with door
// gaps, then the furniture (house_furnishing.cpp); and the tables of room types, categories,
// priors and seed splits.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "house_generation.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::sim {
namespace {

using house_generation::AllEdges;
using house_generation::AssignTypes;
using house_generation::Edge;
using house_generation::FurnishHouse;
using house_generation::Graph;
using house_generation::GrowRooms;
using house_generation::Layout;
using house_generation::Rng;
using house_generation::SampleFootprint;

// Walls on one grid line: kinds[k] 0 none, 1 wall, 2 wall with a door of widths[k].
void EmitWallLine(bool along_y, double line, double s, const std::vector<int32_t>& kinds,
                  const std::vector<double>& widths, BoxScene* scene) {
  constexpr double kHalf = 0.5 * kHouseWallThickness;
  bool open = false, start_door = false;
  double start = 0.0;
  const auto close = [&](double end, bool end_door) {
    const double a = start - (start_door ? 0.0 : kHalf), b = end + (end_door ? 0.0 : kHalf);
    if (b - a > 1e-6) {
      if (along_y) {
        scene->AddWall(line, a, line, b, kHouseWallThickness, kHouseWallHeight);
      } else {
        scene->AddWall(a, line, b, line, kHouseWallThickness, kHouseWallHeight);
      }
    }
    open = false;
  };
  for (size_t k = 0; k < kinds.size(); ++k) {
    const double e0 = k * s;
    if (kinds[k] == 0) {
      if (open) close(e0, false);
      continue;
    }
    if (!open) start = e0, start_door = false, open = true;
    if (kinds[k] == 2) {
      const double c = (k + 0.5) * s;
      close(c - 0.5 * widths[k], true);
      start = c + 0.5 * widths[k];
      start_door = true;
      open = true;
    }
  }
  if (open) close(kinds.size() * s, false);
}
}  // namespace

const char* RoomTypeName(RoomType type) {
  switch (type) {
    case RoomType::kKitchen:
      return "kitchen";
    case RoomType::kLivingRoom:
      return "living_room";
    case RoomType::kBedroom:
      return "bedroom";
    case RoomType::kBathroom:
      return "bathroom";
    case RoomType::kDiningRoom:
      return "dining_room";
    case RoomType::kOffice:
      return "office";
    case RoomType::kHallway:
      return "hallway";
  }
  return "unknown";
}

int32_t House::RoomAt(const Eigen::Vector2d& p) const {
  const int32_t i = static_cast<int32_t>(std::floor(p.x() / cell_size));
  const int32_t j = static_cast<int32_t>(std::floor(p.y() / cell_size));
  if (i < 0 || j < 0 || i >= grid_width || j >= grid_height) return -1;
  return cell_room[j * grid_width + i];
}

const std::vector<std::string>& HouseObjectCategories() {
  // The ObjectNav goals, then the furniture only the houses have (semantic ids follow this).
  static const std::vector<std::string> kCategories = [] {
    std::vector<std::string> c = target::ObjectNavCategoryNames();
    c.insert(c.end(), {"fridge", "desk"});
    return c;
  }();
  return kCategories;
}

int32_t ObjectRoomPrior(const std::string& c, RoomType room) {
  // Columns: kitchen, living, bedroom, bathroom, dining, office, hallway.
  static const std::map<std::string, std::array<int32_t, kNumRoomTypes>> kPriors{
      {"bed", {0, 0, 2, 0, 0, 0, 0}},           {"sofa", {0, 2, 1, 0, 0, 1, 0}},
      {"toilet", {0, 0, 0, 2, 0, 0, 0}},        {"chair", {2, 2, 2, 0, 2, 2, 0}},
      {"plant", {1, 1, 1, 1, 1, 1, 1}},         {"tv_monitor", {0, 2, 1, 0, 0, 1, 0}},
      {"counter", {2, 0, 0, 0, 0, 0, 0}},       {"fridge", {2, 0, 0, 0, 0, 0, 0}},
      {"sink", {2, 0, 0, 2, 0, 0, 0}},          {"chest_of_drawers", {0, 1, 2, 0, 0, 0, 0}},
      {"desk", {0, 1, 2, 0, 0, 2, 0}},          {"table", {1, 2, 0, 0, 2, 1, 0}},
      {"picture", {0, 1, 1, 0, 1, 1, 1}},       {"cabinet", {2, 1, 1, 1, 1, 1, 1}},
      {"cushion", {0, 1, 1, 0, 0, 0, 0}},       {"stool", {1, 0, 0, 0, 1, 0, 0}},
      {"towel", {0, 0, 0, 2, 0, 0, 0}},         {"shower", {0, 0, 0, 1, 0, 0, 0}},
      {"bathtub", {0, 0, 0, 1, 0, 0, 0}},       {"fireplace", {0, 1, 0, 0, 0, 0, 0}},
      {"gym_equipment", {0, 0, 1, 0, 0, 1, 0}}, {"seating", {0, 1, 0, 0, 1, 0, 1}},
      {"clothes", {0, 0, 1, 0, 0, 0, 0}},
  };
  const auto it = kPriors.find(c);
  return it == kPriors.end() ? 0 : it->second[static_cast<int32_t>(room)];
}

SeedSplit SplitOfSeed(uint32_t seed) {
  if (seed < kTrainSeedEnd) return SeedSplit::kTrain;  // kTrainSeedBegin is 0
  if (seed >= kValSeedBegin && seed < kValSeedEnd) return SeedSplit::kVal;
  if (seed >= kTestSeedBegin && seed < kTestSeedEnd) return SeedSplit::kTest;
  return SeedSplit::kNone;
}

const char* SeedSplitName(SeedSplit split) {
  switch (split) {
    case SeedSplit::kTrain:
      return "train";
    case SeedSplit::kVal:
      return "val";
    case SeedSplit::kTest:
      return "test";
    case SeedSplit::kNone:
      return "none";
  }
  return "none";
}

House GenerateHouse(uint32_t seed) {
  Rng rng(seed);
  Layout l;
  Graph g;
  std::vector<RoomType> types;
  std::vector<int32_t> partner;
  std::vector<int32_t> count;
  int32_t n = 0;
  for (int32_t attempt = 0;; ++attempt) {
    while (!SampleFootprint(rng, &l)) {
    }
    const int32_t cells = static_cast<int32_t>(std::count(l.room.begin(), l.room.end(), -2));
    const double area = cells * l.s * l.s;
    const int32_t n_max =
        std::clamp(std::min(cells / 2, static_cast<int32_t>(area / 15.0) + 1), 4, 10);
    n = rng.Int(4, n_max);
    if (!GrowRooms(rng, n, &l)) continue;
    g.n = n;
    g.shared.assign(n, std::vector<int32_t>(n, 0));
    count.assign(n, 0);
    for (int32_t r : l.room) {
      if (r >= 0) ++count[r];
    }
    for (const Edge& e : AllEdges(l)) {
      const auto [a, b] = l.Sides(e);
      if (a >= 0 && b >= 0 && a != b) ++g.shared[a][b], ++g.shared[b][a];
    }
    if (AssignTypes(g, count, &types, &partner) || attempt > 100) break;
  }

  House house;
  house.seed = seed;
  house.cell_size = l.s;
  house.grid_width = l.w;
  house.grid_height = l.h;
  house.cell_room = l.room;
  house.rooms.resize(n);
  for (int32_t r = 0; r < n; ++r) house.rooms[r].type = types[r];
  for (int32_t j = 0; j < l.h; ++j) {
    for (int32_t i = 0; i < l.w; ++i) {
      const int32_t r = l.At(i, j);
      if (r >= 0) house.rooms[r].cells.push_back({i, j});
    }
  }
  for (Room& room : house.rooms) {
    room.area = static_cast<double>(room.cells.size()) * l.s * l.s;
    house.total_area += room.area;
  }

  // Door graph: random spanning tree over non-bathrooms from the living room, with the
  // kitchen-living connection always present, extra doors, bathrooms as leaves.
  std::vector<std::pair<int32_t, int32_t>> links;
  const auto has_link = [&](int32_t a, int32_t b) {
    for (const auto& [x, y] : links) {
      if ((x == a && y == b) || (x == b && y == a)) return true;
    }
    return false;
  };
  int32_t living = -1, kitchen = -1;
  for (int32_t r = 0; r < n; ++r) {
    if (types[r] == RoomType::kLivingRoom) living = r;
    if (types[r] == RoomType::kKitchen) kitchen = r;
  }
  std::vector<bool> in_tree(n, false);
  in_tree[living] = true;
  if (kitchen >= 0 && g.Adjacent(living, kitchen)) {
    links.push_back({living, kitchen});
    in_tree[kitchen] = true;
  }
  for (;;) {
    std::vector<std::pair<int32_t, int32_t>> cand;
    for (int32_t a = 0; a < n; ++a) {
      for (int32_t b = 0; b < n; ++b) {
        if (in_tree[a] && !in_tree[b] && types[b] != RoomType::kBathroom && g.Adjacent(a, b))
          cand.push_back({a, b});
      }
    }
    if (cand.empty()) break;
    const auto pick = cand[rng.Int(0, static_cast<int32_t>(cand.size()) - 1)];
    links.push_back(pick);
    in_tree[pick.second] = true;
  }
  for (int32_t a = 0; a < n; ++a) {
    for (int32_t b = a + 1; b < n; ++b) {
      if (types[a] == RoomType::kBathroom || types[b] == RoomType::kBathroom) continue;
      if (g.Adjacent(a, b) && !has_link(a, b) && rng.Chance(0.2)) links.push_back({a, b});
    }
  }
  for (int32_t b = 0; b < n; ++b) {
    if (types[b] == RoomType::kBathroom && partner[b] >= 0) links.push_back({partner[b], b});
  }

  const std::vector<Edge> edges = AllEdges(l);
  std::map<std::pair<int32_t, int32_t>, size_t> door_on_edge;  // (line key, index) -> door
  const auto edge_key = [&](const Edge& e) {
    return e.wall_along_y ? std::make_pair(e.i, e.j) : std::make_pair(1000 + e.j, e.i);
  };
  const auto add_door = [&](const Edge& e, int32_t a, int32_t b, double width, bool open) {
    Door d;
    d.wall_along_y = e.wall_along_y;
    d.centre = e.wall_along_y ? Eigen::Vector2d(e.i * l.s, (e.j + 0.5) * l.s)
                              : Eigen::Vector2d((e.i + 0.5) * l.s, e.j * l.s);
    d.width = width;
    d.room_a = a;
    d.room_b = b;
    d.open_plan = open;
    door_on_edge[edge_key(e)] = house.doors.size();
    house.doors.push_back(d);
  };
  bool kitchen_open = false;
  for (const auto& [a, b] : links) {
    std::vector<Edge> shared;
    for (const Edge& e : edges) {
      const auto [x, y] = l.Sides(e);
      if ((x == a && y == b) || (x == b && y == a)) shared.push_back(e);
    }
    const Edge e = shared[rng.Int(0, static_cast<int32_t>(shared.size()) - 1)];
    const bool kl = (a == living && b == kitchen) || (a == kitchen && b == living);
    const bool open = kl && rng.Chance(0.6);
    kitchen_open |= open;
    add_door(e, a, b, open ? l.s : 0.9 + 0.05 * rng.Int(0, 2), open);
  }
  {
    // Exterior door: living room, else hallway, else kitchen, else any non-bathroom.
    std::vector<Edge> outside;
    for (RoomType want : {RoomType::kLivingRoom, RoomType::kHallway, RoomType::kKitchen,
                          RoomType::kBedroom, RoomType::kDiningRoom, RoomType::kOffice}) {
      for (const Edge& e : edges) {
        const auto [x, y] = l.Sides(e);
        if ((x < 0) == (y < 0)) continue;
        if (types[x < 0 ? y : x] == want && !door_on_edge.count(edge_key(e))) outside.push_back(e);
      }
      if (!outside.empty()) break;
    }
    if (!outside.empty()) {
      const Edge e = outside[rng.Int(0, static_cast<int32_t>(outside.size()) - 1)];
      const auto [x, y] = l.Sides(e);
      add_door(e, x < 0 ? y : x, -1, 1.0, false);
    }
  }

  // Walls along every boundary between different rooms or the exterior, with door gaps; an
  // open-plan kitchen-living pair has no wall between them at all.
  const auto wall_kind = [&](const Edge& e) -> int32_t {
    const auto [a, b] = l.Sides(e);
    if (a == b) return 0;
    if (kitchen_open && ((a == living && b == kitchen) || (a == kitchen && b == living))) return 0;
    const auto it = door_on_edge.find(edge_key(e));
    if (it != door_on_edge.end()) return house.doors[it->second].open_plan ? 0 : 2;
    return 1;
  };
  for (int32_t i = 0; i <= l.w; ++i) {
    std::vector<int32_t> kinds(l.h);
    std::vector<double> widths(l.h, 0.0);
    for (int32_t j = 0; j < l.h; ++j) {
      kinds[j] = wall_kind({true, i, j});
      if (kinds[j] == 2) widths[j] = house.doors[door_on_edge[edge_key({true, i, j})]].width;
    }
    EmitWallLine(true, i * l.s, l.s, kinds, widths, &house.scene);
  }
  for (int32_t j = 0; j <= l.h; ++j) {
    std::vector<int32_t> kinds(l.w);
    std::vector<double> widths(l.w, 0.0);
    for (int32_t i = 0; i < l.w; ++i) {
      kinds[i] = wall_kind({false, i, j});
      if (kinds[i] == 2) widths[i] = house.doors[door_on_edge[edge_key({false, i, j})]].width;
    }
    EmitWallLine(false, j * l.s, l.s, kinds, widths, &house.scene);
  }
  house.bounds_min = Eigen::Vector2d::Constant(-0.5 * kHouseWallThickness);
  house.bounds_max = Eigen::Vector2d(l.w * l.s, l.h * l.s).array() + 0.5 * kHouseWallThickness;

  // Objects, room by room, priority objects first.
  FurnishHouse(rng, l, types, kitchen_open ? living : -1, kitchen_open ? kitchen : -1, &house);
  return house;
}

}  // namespace intentnav::sim
