#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>

#include "intentnav/sim/world/house.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::sim {
namespace {

// Portable random numbers: std::mt19937 is specified bit-exactly, the distributions are not,
// so they are written out here.
class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  uint32_t Next() { return static_cast<uint32_t>(gen_()); }
  // Uniform integer in [lo, hi] (rejection sampling, no modulo bias).
  int32_t Int(int32_t lo, int32_t hi) {
    if (hi <= lo) return lo;
    const uint64_t range = static_cast<uint64_t>(hi - lo) + 1u;
    const uint64_t limit = (uint64_t{1} << 32) - ((uint64_t{1} << 32) % range);
    uint64_t v = 0;
    do {
      v = Next();
    } while (v >= limit);
    return lo + static_cast<int32_t>(v % range);
  }
  double Uniform() { return static_cast<double>(Next() >> 8) * (1.0 / 16777216.0); }
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  bool Chance(double p) { return Uniform() < p; }

 private:
  std::mt19937 gen_;
};

struct Rect {
  Eigen::Vector2d min;
  Eigen::Vector2d max;
};

bool Overlap(const Rect& a, const Rect& b, double gap = 0.0) {
  return a.min.x() < b.max.x() + gap && b.min.x() < a.max.x() + gap &&
         a.min.y() < b.max.y() + gap && b.min.y() < a.max.y() + gap;
}

// A unit edge of the cell grid. Vertical (wall_along_y): the line x = i * s between cells
// (i - 1, j) and (i, j). Horizontal: the line y = j * s between (i, j - 1) and (i, j).
struct Edge {
  bool wall_along_y = false;
  int32_t i = 0;
  int32_t j = 0;
};

struct Layout {
  double s = 2.0;
  int32_t w = 0;
  int32_t h = 0;
  std::vector<int32_t> room;  // -1 outside, -2 unassigned interior, else the room index
  int32_t At(int32_t i, int32_t j) const {
    if (i < 0 || j < 0 || i >= w || j >= h) return -1;
    return room[j * w + i];
  }
  // The rooms on the low and high side of an edge.
  std::pair<int32_t, int32_t> Sides(const Edge& e) const {
    return e.wall_along_y ? std::make_pair(At(e.i - 1, e.j), At(e.i, e.j))
                          : std::make_pair(At(e.i, e.j - 1), At(e.i, e.j));
  }
};

std::vector<Edge> AllEdges(const Layout& l) {
  std::vector<Edge> edges;
  for (int32_t i = 0; i <= l.w; ++i) {
    for (int32_t j = 0; j < l.h; ++j) edges.push_back({true, i, j});
  }
  for (int32_t j = 0; j <= l.h; ++j) {
    for (int32_t i = 0; i < l.w; ++i) edges.push_back({false, i, j});
  }
  return edges;
}

bool SampleFootprint(Rng& rng, Layout* l) {
  l->s = 1.6 + 0.05 * rng.Int(0, 12);
  l->w = rng.Int(3, 8);
  l->h = rng.Int(3, 7);
  l->room.assign(static_cast<size_t>(l->w * l->h), -2);
  // Corner cuts: at most (n - 1) / 2 cells per side, so a full row and column remain and the
  // interior stays connected.
  for (int32_t c = 0; c < 4; ++c) {
    if (!rng.Chance(0.35)) continue;
    const int32_t cw = rng.Int(1, std::max(1, (l->w - 1) / 2));
    const int32_t ch = rng.Int(1, std::max(1, (l->h - 1) / 2));
    for (int32_t dj = 0; dj < ch; ++dj) {
      for (int32_t di = 0; di < cw; ++di) {
        const int32_t i = (c & 1) ? l->w - 1 - di : di;
        const int32_t j = (c & 2) ? l->h - 1 - dj : dj;
        l->room[j * l->w + i] = -1;
      }
    }
  }
  const auto cells = std::count(l->room.begin(), l->room.end(), -2);
  const double area = static_cast<double>(cells) * l->s * l->s;
  return cells >= 8 && area >= 50.0 && area <= 250.0;
}

// Constrained growth: seeds spread apart, then the room furthest below its target share grows
// by the frontier cell with most neighbours already in the room (compact rooms).
bool GrowRooms(Rng& rng, int32_t n, Layout* l) {
  std::vector<int32_t> interior;
  for (int32_t k = 0; k < l->w * l->h; ++k) {
    if (l->room[k] == -2) interior.push_back(k);
  }
  const int32_t total = static_cast<int32_t>(interior.size());
  std::vector<int32_t> seeds;
  seeds.push_back(interior[rng.Int(0, total - 1)]);
  while (static_cast<int32_t>(seeds.size()) < n) {
    int32_t best = -1, best_d = -1;
    for (int32_t t = 0; t < 8; ++t) {
      const int32_t c = interior[rng.Int(0, total - 1)];
      if (std::find(seeds.begin(), seeds.end(), c) != seeds.end()) continue;
      int32_t d = 1 << 20;
      for (int32_t sd : seeds) {
        d = std::min(d, std::abs(sd % l->w - c % l->w) + std::abs(sd / l->w - c / l->w));
      }
      if (d > best_d) best = c, best_d = d;
    }
    if (best < 0) continue;
    seeds.push_back(best);
  }
  std::vector<double> weight(n);
  std::vector<int32_t> count(n, 1);
  for (int32_t r = 0; r < n; ++r) {
    l->room[seeds[r]] = r;
    // Seed 0 grows into the living room; the last one or two stay small (bathrooms).
    const bool small = r == n - 1 || (n >= 8 && r == n - 2);
    weight[r] = r == 0 ? 2.5 : small ? 0.35 : rng.Uniform(0.7, 1.6);
  }
  static constexpr std::array<std::array<int32_t, 2>, 4> kNbr{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  for (int32_t assigned = n; assigned < total;) {
    std::vector<int32_t> order(n);
    for (int32_t r = 0; r < n; ++r) order[r] = r;
    std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
      return count[a] / weight[a] < count[b] / weight[b];
    });
    bool grown = false;
    for (int32_t r : order) {
      std::vector<int32_t> best_cells;
      int32_t best_score = 0;
      for (int32_t c : interior) {
        if (l->room[c] != -2) continue;
        const int32_t ci = c % l->w, cj = c / l->w;
        int32_t score = 0;
        for (const auto& d : kNbr) score += l->At(ci + d[0], cj + d[1]) == r ? 1 : 0;
        if (score == 0 || score < best_score) continue;
        if (score > best_score) best_cells.clear(), best_score = score;
        best_cells.push_back(c);
      }
      if (best_cells.empty()) continue;
      l->room[best_cells[rng.Int(0, static_cast<int32_t>(best_cells.size()) - 1)]] = r;
      ++count[r];
      ++assigned;
      grown = true;
      break;
    }
    if (!grown) return false;
  }
  return true;
}

struct Graph {
  int32_t n = 0;
  std::vector<std::vector<int32_t>> shared;  // shared edge counts between rooms
  bool Adjacent(int32_t a, int32_t b) const { return shared[a][b] > 0; }
  int32_t Degree(int32_t a) const {
    int32_t d = 0;
    for (int32_t b = 0; b < n; ++b) d += (b != a && shared[a][b] > 0) ? 1 : 0;
    return d;
  }
  // True when the rooms not excluded form one connected component.
  bool Connected(const std::vector<bool>& excluded) const {
    int32_t start = -1, want = 0;
    for (int32_t r = 0; r < n; ++r) {
      if (!excluded[r]) ++want, start = start < 0 ? r : start;
    }
    if (start < 0) return true;
    std::vector<bool> seen(n, false);
    std::vector<int32_t> stack{start};
    seen[start] = true;
    int32_t got = 0;
    while (!stack.empty()) {
      const int32_t a = stack.back();
      stack.pop_back();
      ++got;
      for (int32_t b = 0; b < n; ++b) {
        if (!excluded[b] && !seen[b] && Adjacent(a, b)) seen[b] = true, stack.push_back(b);
      }
    }
    return got == want;
  }
};

// Room types by rules; bath_partner[r] is the hallway or bedroom a bathroom opens onto.
bool AssignTypes(const Graph& g, const std::vector<int32_t>& count, std::vector<RoomType>* types,
                 std::vector<int32_t>* bath_partner) {
  const int32_t n = g.n;
  types->assign(n, RoomType::kBedroom);
  bath_partner->assign(n, -1);
  std::vector<bool> used(n, false);
  int32_t living = 0;
  for (int32_t r = 1; r < n; ++r) living = count[r] > count[living] ? r : living;
  int32_t kitchen = -1;
  for (int32_t r = 0; r < n; ++r) {
    if (r != living && g.Adjacent(living, r) && (kitchen < 0 || count[r] > count[kitchen]))
      kitchen = r;
  }
  if (kitchen < 0) return false;
  (*types)[living] = RoomType::kLivingRoom;
  (*types)[kitchen] = RoomType::kKitchen;
  used[living] = used[kitchen] = true;
  int32_t hallway = -1;
  if (n >= 6) {
    for (int32_t r = 0; r < n; ++r) {
      if (used[r]) continue;
      if (hallway < 0 || g.Degree(r) > g.Degree(hallway) ||
          (g.Degree(r) == g.Degree(hallway) && count[r] < count[hallway]))
        hallway = r;
    }
    (*types)[hallway] = RoomType::kHallway;
    used[hallway] = true;
  }
  std::vector<int32_t> rest;
  for (int32_t r = 0; r < n; ++r) {
    if (!used[r]) rest.push_back(r);
  }
  std::stable_sort(rest.begin(), rest.end(),
                   [&](int32_t a, int32_t b) { return count[a] < count[b]; });
  const size_t want_baths = n >= 8 ? 2 : 1;
  std::vector<bool> bath(n, false);
  size_t baths = 0;
  const auto partner_ok = [&](int32_t p) {
    return (*types)[p] == RoomType::kHallway || ((*types)[p] == RoomType::kBedroom && !bath[p]);
  };
  for (int32_t c : rest) {
    if (baths == want_baths || baths + 1 >= rest.size()) break;  // keep a bedroom
    bath[c] = true;
    bool has_partner = false;
    for (int32_t p = 0; p < n; ++p) has_partner |= p != c && g.Adjacent(c, p) && partner_ok(p);
    if (!has_partner || !g.Connected(bath)) {
      bath[c] = false;
      continue;
    }
    ++baths;
  }
  if (baths == 0) return false;
  for (int32_t r = 0; r < n; ++r) {
    if (bath[r]) (*types)[r] = RoomType::kBathroom;
  }
  // Bathroom partners: a hallway first, else the bedroom with the longest shared wall.
  const auto pick_partners = [&]() {
    for (int32_t b = 0; b < n; ++b) {
      if (!bath[b]) continue;
      int32_t best = -1;
      for (int32_t p = 0; p < n; ++p) {
        if (p == b || !g.Adjacent(b, p) || !partner_ok(p)) continue;
        const auto key = [&](int32_t q) {
          return ((*types)[q] == RoomType::kHallway ? 1000 : 0) + g.shared[b][q];
        };
        if (best < 0 || key(p) > key(best)) best = p;
      }
      if (best < 0) return false;
      (*bath_partner)[b] = best;
    }
    return true;
  };
  std::vector<int32_t> bedrooms;
  for (int32_t r : rest) {
    if (!bath[r]) bedrooms.push_back(r);
  }
  // Larger houses get a dining room (next to the kitchen or living room) and an office.
  const auto convert = [&](RoomType t, bool near_kitchen) {
    for (auto it = bedrooms.rbegin(); it != bedrooms.rend(); ++it) {
      const int32_t r = *it;
      if (near_kitchen && !g.Adjacent(r, kitchen) && !g.Adjacent(r, living)) continue;
      (*types)[r] = t;
      if (pick_partners()) {
        bedrooms.erase(std::next(it).base());
        return;
      }
      (*types)[r] = RoomType::kBedroom;
    }
  };
  if (bedrooms.size() >= 3) convert(RoomType::kDiningRoom, true);
  if (bedrooms.size() >= 3) convert(RoomType::kOffice, false);
  return pick_partners();
}

// ---------------------------------------------------------------------------------------------
// Object placement.

enum class Mount { kWall, kFree, kNearTable, kOnTop, kHung };

struct ObjectShape {
  double length;  // along the wall (or x for free objects)
  double depth;
  double z_min;
  double z_max;
  Mount mount;
};

ObjectShape ShapeOf(const std::string& c, Rng& rng) {
  if (c == "bed") return {rng.Uniform(1.4, 1.8), 2.0, 0.0, 0.55, Mount::kWall};
  if (c == "sofa") return {rng.Uniform(1.8, 2.2), 0.9, 0.0, 0.45, Mount::kWall};
  if (c == "tv_monitor") return {rng.Uniform(1.0, 1.4), 0.4, 0.6, 1.1, Mount::kWall};
  if (c == "table") return {rng.Uniform(1.2, 1.6), rng.Uniform(0.8, 1.0), 0.0, 0.76, Mount::kFree};
  if (c == "chair") return {0.45, 0.45, 0.0, 0.9, Mount::kNearTable};
  if (c == "stool") return {0.35, 0.35, 0.0, 0.65, Mount::kNearTable};
  if (c == "counter") return {rng.Uniform(1.6, 2.4), 0.6, 0.0, 0.9, Mount::kWall};
  if (c == "fridge") return {0.7, 0.7, 0.0, 1.8, Mount::kWall};
  if (c == "sink") return {rng.Uniform(0.6, 0.8), 0.5, 0.0, 0.9, Mount::kWall};
  if (c == "cabinet") return {rng.Uniform(0.8, 1.2), 0.45, 0.0, 2.0, Mount::kWall};
  if (c == "chest_of_drawers") return {1.0, 0.5, 0.0, 0.9, Mount::kWall};
  if (c == "desk") return {1.2, 0.6, 0.0, 0.75, Mount::kWall};
  if (c == "plant") return {0.4, 0.4, 0.0, 1.0, Mount::kFree};
  if (c == "toilet") return {0.4, 0.7, 0.0, 0.45, Mount::kWall};
  if (c == "towel") return {0.6, 0.08, 0.9, 1.5, Mount::kWall};
  if (c == "shower") return {0.9, 0.9, 0.0, 2.0, Mount::kWall};
  if (c == "bathtub") return {1.6, 0.75, 0.0, 0.55, Mount::kWall};
  if (c == "fireplace") return {1.2, 0.4, 0.0, 1.1, Mount::kWall};
  if (c == "gym_equipment") return {1.6, 0.7, 0.0, 1.2, Mount::kFree};
  if (c == "seating") return {1.2, 0.45, 0.0, 0.45, Mount::kWall};
  if (c == "clothes") return {0.6, 0.4, 0.0, 1.2, Mount::kWall};
  if (c == "cushion") return {0.4, 0.4, 0.0, 0.15, Mount::kOnTop};
  if (c == "picture") return {rng.Uniform(0.6, 1.0), 0.025, 1.55, 2.0, Mount::kHung};
  return {0.5, 0.5, 0.0, 0.5, Mount::kFree};
}

// Per room type: priority objects first (always tried), then optional ones with a chance.
struct PlanItem {
  const char* category;
  double chance;
  int32_t max_count;
};

std::vector<PlanItem> PlanOf(RoomType t) {
  switch (t) {
    case RoomType::kBedroom:
      return {{"bed", 1.0, 1},         {"chest_of_drawers", 0.7, 1},
              {"desk", 0.5, 1},        {"chair", 0.6, 1},
              {"cushion", 0.6, 2},     {"plant", 0.4, 1},
              {"clothes", 0.3, 1},     {"sofa", 0.2, 1},
              {"tv_monitor", 0.25, 1}, {"gym_equipment", 0.15, 1},
              {"cabinet", 0.3, 1},     {"picture", 0.5, 2}};
    case RoomType::kLivingRoom:
      return {{"tv_monitor", 1.0, 1}, {"table", 1.0, 1},
              {"sofa", 1.0, 1},       {"chair", 0.9, 4},
              {"cushion", 0.6, 2},    {"plant", 0.7, 2},
              {"picture", 0.6, 2},    {"fireplace", 0.25, 1},
              {"seating", 0.3, 1},    {"chest_of_drawers", 0.3, 1},
              {"cabinet", 0.3, 1},    {"desk", 0.2, 1}};
    case RoomType::kKitchen:
      return {{"counter", 1.0, 1}, {"sink", 0.9, 1},  {"fridge", 0.8, 1}, {"cabinet", 0.6, 1},
              {"table", 0.5, 1},   {"chair", 0.8, 3}, {"stool", 0.4, 2},  {"plant", 0.3, 1}};
    case RoomType::kBathroom:
      return {{"toilet", 1.0, 1}, {"sink", 1.0, 1},    {"shower", 0.4, 1}, {"bathtub", 0.4, 1},
              {"towel", 0.7, 1},  {"cabinet", 0.3, 1}, {"plant", 0.2, 1}};
    case RoomType::kDiningRoom:
      return {{"table", 1.0, 1},   {"chair", 1.0, 6},   {"cabinet", 0.4, 1}, {"plant", 0.5, 1},
              {"picture", 0.5, 2}, {"seating", 0.3, 1}, {"stool", 0.2, 1}};
    case RoomType::kOffice:
      return {{"desk", 1.0, 1},          {"chair", 1.0, 2},      {"cabinet", 0.6, 1},
              {"plant", 0.5, 1},         {"tv_monitor", 0.3, 1}, {"sofa", 0.2, 1},
              {"gym_equipment", 0.2, 1}, {"picture", 0.4, 1},    {"table", 0.2, 1}};
    case RoomType::kHallway:
      return {{"plant", 0.4, 1}, {"seating", 0.3, 1}, {"cabinet", 0.3, 1}, {"picture", 0.5, 2}};
  }
  return {};
}

struct Placer {
  const Layout& l;
  const std::vector<Door>& doors;
  std::vector<Rect> door_zones;
  std::vector<PlacedObject>* objects;
  int32_t open_a = -1;  // the open-plan pair, if any
  int32_t open_b = -1;

  bool RectInRoom(const Rect& r, int32_t room, double margin) const {
    const int32_t i0 = static_cast<int32_t>(std::floor((r.min.x() - margin) / l.s));
    const int32_t i1 = static_cast<int32_t>(std::floor((r.max.x() + margin) / l.s));
    const int32_t j0 = static_cast<int32_t>(std::floor((r.min.y() - margin) / l.s));
    const int32_t j1 = static_cast<int32_t>(std::floor((r.max.y() + margin) / l.s));
    for (int32_t j = j0; j <= j1; ++j) {
      for (int32_t i = i0; i <= i1; ++i) {
        if (l.At(i, j) != room) return false;
      }
    }
    return true;
  }

  // Reserved z range of an object: floor objects block everything below their top.
  static std::pair<double, double> Reserve(const PlacedObject& o, Mount m) {
    if (m == Mount::kHung || m == Mount::kOnTop) return {o.z_min, o.z_max};
    return {0.0, o.z_max};
  }

  bool Collides(const Rect& r, double z0, double z1, int32_t skip) const {
    for (size_t k = 0; k < objects->size(); ++k) {
      if (static_cast<int32_t>(k) == skip) continue;
      const PlacedObject& o = (*objects)[k];
      const double oz0 = o.category == "picture" || o.category == "cushion" ? o.z_min : 0.0;
      if (z0 >= o.z_max || oz0 >= z1) continue;
      if (Overlap(r, {o.min, o.max}, 0.02)) return true;
    }
    return false;
  }

  // The agent (with margin) can still get between all doors of the room.
  bool RoomPassable(int32_t room) const {
    constexpr double kRes = 0.05, kAgent = 0.22, kWall = 0.5 * kHouseWallThickness;
    int32_t ci0 = l.w, ci1 = -1, cj0 = l.h, cj1 = -1;
    for (int32_t j = 0; j < l.h; ++j) {
      for (int32_t i = 0; i < l.w; ++i) {
        if (l.At(i, j) != room) continue;
        ci0 = std::min(ci0, i), ci1 = std::max(ci1, i), cj0 = std::min(cj0, j),
        cj1 = std::max(cj1, j);
      }
    }
    const double x0 = ci0 * l.s, y0 = cj0 * l.s;
    const int32_t nx = static_cast<int32_t>((ci1 + 1 - ci0) * l.s / kRes);
    const int32_t ny = static_cast<int32_t>((cj1 + 1 - cj0) * l.s / kRes);
    std::vector<Rect> obstacles;
    for (const PlacedObject& o : *objects) {
      if (o.room == room && o.z_min < 1.5)
        obstacles.push_back({o.min.array() - kAgent, o.max.array() + kAgent});
    }
    std::vector<uint8_t> free(static_cast<size_t>(nx * ny), 0);
    for (int32_t v = 0; v < ny; ++v) {
      for (int32_t u = 0; u < nx; ++u) {
        const Eigen::Vector2d p(x0 + (u + 0.5) * kRes, y0 + (v + 0.5) * kRes);
        const Rect sq{p.array() - (kAgent + kWall), p.array() + (kAgent + kWall)};
        if (!RectInRoom(sq, room, 0.0)) continue;
        bool blocked = false;
        for (const Rect& r : obstacles) {
          if (p.x() > r.min.x() && p.x() < r.max.x() && p.y() > r.min.y() && p.y() < r.max.y()) {
            blocked = true;
            break;
          }
        }
        free[v * nx + u] = blocked ? 0 : 1;
      }
    }
    std::vector<int32_t> anchors;
    for (const Door& d : doors) {
      if (d.room_a != room && d.room_b != room) continue;
      // Step 0.4 m from the door centre into this room.
      for (double sgn : {-1.0, 1.0}) {
        Eigen::Vector2d p = d.centre;
        (d.wall_along_y ? p.x() : p.y()) += sgn * 0.4;
        if (l.At(static_cast<int32_t>(std::floor(p.x() / l.s)),
                 static_cast<int32_t>(std::floor(p.y() / l.s))) != room)
          continue;
        const int32_t u = static_cast<int32_t>((p.x() - x0) / kRes);
        const int32_t v = static_cast<int32_t>((p.y() - y0) / kRes);
        if (u < 0 || v < 0 || u >= nx || v >= ny || !free[v * nx + u]) return false;
        anchors.push_back(v * nx + u);
      }
    }
    if (anchors.size() < 2) return true;
    std::vector<uint8_t> seen(free.size(), 0);
    std::vector<int32_t> stack{anchors[0]};
    seen[anchors[0]] = 1;
    while (!stack.empty()) {
      const int32_t c = stack.back();
      stack.pop_back();
      const int32_t u = c % nx, v = c / nx;
      const std::array<std::array<int32_t, 2>, 4> nb{
          {{u + 1, v}, {u - 1, v}, {u, v + 1}, {u, v - 1}}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
        const int32_t k = q[1] * nx + q[0];
        if (free[k] && !seen[k]) seen[k] = 1, stack.push_back(k);
      }
    }
    for (int32_t a : anchors) {
      if (!seen[a]) return false;
    }
    return true;
  }

  // Boundary edges of a room that carry a wall (no open-plan edges), with the inward normal.
  struct WallEdge {
    Edge e;
    int32_t inward;  // +1: room on the high side
    bool has_door;
  };
  std::vector<WallEdge> WallEdges(int32_t room) const {
    std::vector<WallEdge> out;
    for (const Edge& e : AllEdges(l)) {
      const auto [a, b] = l.Sides(e);
      if ((a == room) == (b == room)) continue;
      bool open = (a == open_a && b == open_b) || (a == open_b && b == open_a), door = false;
      const double line = (e.wall_along_y ? e.i : e.j) * l.s;
      const double mid = ((e.wall_along_y ? e.j : e.i) + 0.5) * l.s;
      for (const Door& d : doors) {
        if (d.wall_along_y != e.wall_along_y) continue;
        const double dl = d.wall_along_y ? d.centre.x() : d.centre.y();
        const double dm = d.wall_along_y ? d.centre.y() : d.centre.x();
        if (std::abs(dl - line) < 1e-6 && std::abs(dm - mid) < 1e-6) {
          door = true;
          open |= d.open_plan;
        }
      }
      if (!open) out.push_back({e, b == room ? 1 : -1, door});
    }
    return out;
  }

  // Tries to place one object; returns false when no valid spot was found.
  bool Place(Rng& rng, const std::string& cat, int32_t room, int32_t attempts) {
    const std::vector<WallEdge> walls = WallEdges(room);
    std::vector<int32_t> room_cells;
    for (int32_t k = 0; k < l.w * l.h; ++k) {
      if (l.room[k] == room) room_cells.push_back(k);
    }
    int32_t host = -1;  // table for chairs, bed or sofa for cushions
    for (size_t k = 0; k < objects->size(); ++k) {
      const PlacedObject& o = (*objects)[k];
      if (o.room != room) continue;
      if ((cat == "chair" || cat == "stool") && (o.category == "table" || o.category == "desk"))
        host = static_cast<int32_t>(k);
      if (cat == "cushion" && (o.category == "sofa" || o.category == "bed"))
        host = static_cast<int32_t>(k);
    }
    for (int32_t attempt = 0; attempt < attempts; ++attempt) {
      ObjectShape sh = ShapeOf(cat, rng);
      if (sh.mount == Mount::kOnTop && host < 0) return false;
      if (sh.mount == Mount::kNearTable && (host < 0 || rng.Chance(0.3))) sh.mount = Mount::kFree;
      Rect r;
      double z0 = sh.z_min, z1 = sh.z_max;
      if (sh.mount == Mount::kWall || sh.mount == Mount::kHung) {
        if (walls.empty()) return false;
        const WallEdge& we = walls[rng.Int(0, static_cast<int32_t>(walls.size()) - 1)];
        if (sh.mount == Mount::kHung && (we.has_door || sh.length > l.s - 0.3)) continue;
        const double line = (we.e.wall_along_y ? we.e.i : we.e.j) * l.s;
        const double e0 = (we.e.wall_along_y ? we.e.j : we.e.i) * l.s;
        const double off = sh.mount == Mount::kHung ? 0.052 : 0.08;
        const double a0 = sh.mount == Mount::kHung
                              ? rng.Uniform(e0 + 0.1, e0 + l.s - 0.1 - sh.length)
                              : rng.Uniform(e0 - sh.length + 0.3, e0 + l.s - 0.3);
        const double p0 = line + we.inward * off, p1 = line + we.inward * (off + sh.depth);
        const double pmin = std::min(p0, p1), pmax = std::max(p0, p1);
        if (we.e.wall_along_y) {
          r = {{pmin, a0}, {pmax, a0 + sh.length}};
        } else {
          r = {{a0, pmin}, {a0 + sh.length, pmax}};
        }
      } else if (sh.mount == Mount::kOnTop) {
        const PlacedObject& h = (*objects)[host];
        const Eigen::Vector2d ext = h.max - h.min;
        if (ext.x() < sh.length || ext.y() < sh.depth) return false;
        // One draw per statement: argument evaluation order differs between compilers.
        const double lo_x = rng.Uniform(h.min.x(), h.max.x() - sh.length);
        const double lo_y = rng.Uniform(h.min.y(), h.max.y() - sh.depth);
        const Eigen::Vector2d lo(lo_x, lo_y);
        r = {lo, lo + Eigen::Vector2d(sh.length, sh.depth)};
        z0 = h.z_max;
        z1 = h.z_max + sh.z_max;
      } else if (sh.mount == Mount::kNearTable) {
        const PlacedObject& t = (*objects)[host];
        const int32_t side = rng.Int(0, 3);
        const double gap = rng.Uniform(0.05, 0.15), half = 0.5 * sh.length;
        Eigen::Vector2d c;
        if (side < 2) {
          c.x() = rng.Uniform(t.min.x() + half, t.max.x() - half);
          c.y() = side == 0 ? t.min.y() - gap - half : t.max.y() + gap + half;
        } else {
          c.y() = rng.Uniform(t.min.y() + half, t.max.y() - half);
          c.x() = side == 2 ? t.min.x() - gap - half : t.max.x() + gap + half;
        }
        r = {c.array() - half, c.array() + half};
      } else {
        const int32_t k = room_cells[rng.Int(0, static_cast<int32_t>(room_cells.size()) - 1)];
        const bool swap = rng.Chance(0.5);
        const double lx = swap ? sh.depth : sh.length, ly = swap ? sh.length : sh.depth;
        const double u = rng.Uniform();  // one draw per statement (evaluation order)
        const double v = rng.Uniform();
        const Eigen::Vector2d c((k % l.w + u) * l.s, (k / l.w + v) * l.s);
        r = {{c.x() - 0.5 * lx, c.y() - 0.5 * ly}, {c.x() + 0.5 * lx, c.y() + 0.5 * ly}};
      }
      if (sh.mount != Mount::kHung && sh.mount != Mount::kOnTop) {
        if (!RectInRoom(r, room, 0.07)) continue;
        bool in_zone = false;
        for (const Rect& z : door_zones) in_zone |= Overlap(r, z);
        if (in_zone) continue;
      }
      if (Collides(r, sh.mount == Mount::kHung || sh.mount == Mount::kOnTop ? z0 : 0.0, z1,
                   sh.mount == Mount::kOnTop ? host : -1))
        continue;
      PlacedObject o;
      o.category = cat;
      o.min = r.min;
      o.max = r.max;
      o.z_min = z0;
      o.z_max = z1;
      o.room = room;
      o.instance_id = static_cast<int32_t>(objects->size()) + 1;
      objects->push_back(o);
      if (z0 < 1.5 && !RoomPassable(room)) {
        objects->pop_back();
        continue;
      }
      return true;
    }
    return false;
  }
};

void AddObjectBoxes(const PlacedObject& o, BoxScene* scene) {
  const Eigen::Vector3d lo(o.min.x(), o.min.y(), o.z_min), hi(o.max.x(), o.max.y(), o.z_max);
  const auto legs = [&](double z_top, double leg) {
    for (double x : {o.min.x(), o.max.x() - leg}) {
      for (double y : {o.min.y(), o.max.y() - leg})
        scene->AddBox({x, y, 0.0}, {x + leg, y + leg, z_top}, o.category);
    }
  };
  if (o.category == "table") {
    scene->AddBox({lo.x(), lo.y(), 0.72}, {hi.x(), hi.y(), 0.76}, o.category);
    legs(0.72, 0.04);
  } else if (o.category == "chair") {
    scene->AddBox({lo.x(), lo.y(), 0.42}, {hi.x(), hi.y(), 0.46}, o.category);
    legs(0.42, 0.03);
    scene->AddBox({lo.x(), lo.y(), 0.46}, {hi.x(), lo.y() + 0.05, 0.9}, o.category);
  } else if (o.category == "stool") {
    scene->AddBox({lo.x(), lo.y(), 0.6}, {hi.x(), hi.y(), 0.65}, o.category);
    legs(0.6, 0.03);
  } else if (o.category == "tv_monitor") {
    scene->AddBox({lo.x(), lo.y(), 0.0}, {hi.x(), hi.y(), 0.6}, "tv_stand");
    const Eigen::Vector2d c = 0.5 * (o.min + o.max);
    const bool along_x = (o.max.x() - o.min.x()) >= (o.max.y() - o.min.y());
    if (along_x) {
      scene->AddBox({lo.x(), c.y() - 0.04, 0.6}, {hi.x(), c.y() + 0.04, 1.1}, o.category);
    } else {
      scene->AddBox({c.x() - 0.04, lo.y(), 0.6}, {c.x() + 0.04, hi.y(), 1.1}, o.category);
    }
  } else {
    scene->AddBox(lo, hi, o.category);
  }
}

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
  Placer placer{
      l, house.doors, {}, &house.objects, kitchen_open ? living : -1, kitchen_open ? kitchen : -1};
  for (const Door& d : house.doors) {
    const double half = 0.5 * d.width + 0.1;
    Rect z;
    if (d.wall_along_y) {
      z = {{d.centre.x() - kDoorClearance, d.centre.y() - half},
           {d.centre.x() + kDoorClearance, d.centre.y() + half}};
    } else {
      z = {{d.centre.x() - half, d.centre.y() - kDoorClearance},
           {d.centre.x() + half, d.centre.y() + kDoorClearance}};
    }
    placer.door_zones.push_back(z);
  }
  for (int32_t r = 0; r < n; ++r) {
    for (const PlanItem& item : PlanOf(types[r])) {
      for (int32_t k = 0; k < item.max_count; ++k) {
        if (!rng.Chance(item.chance)) break;
        if (!placer.Place(rng, item.category, r, item.chance >= 1.0 ? 300 : 60)) break;
      }
    }
  }
  for (const PlacedObject& o : house.objects) AddObjectBoxes(o, &house.scene);
  return house;
}

}  // namespace intentnav::sim
