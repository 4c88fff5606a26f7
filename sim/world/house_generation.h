// The house generator's internals, shared by its three stages: the layout (footprint, rooms
// grown on the cell grid, room types), the furnishing (objects placed by room plans) and the
// generator that joins them with doors and walls (house_generator.cpp). Not installed and not
// included outside sim/world/.
#pragma once

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "intentnav/sim/world/house.h"

namespace intentnav::sim::house_generation {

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

inline bool Overlap(const Rect& a, const Rect& b, double gap = 0.0) {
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

// Every unit edge of the layout's grid: vertical lines first, then horizontal ones.
std::vector<Edge> AllEdges(const Layout& l);

// Draws a footprint (cell size, grid, corner cuts); false when its area is out of range.
bool SampleFootprint(Rng& rng, Layout* l);

// Grows n rooms over the interior cells; false when growth got stuck.
bool GrowRooms(Rng& rng, int32_t n, Layout* l);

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
                 std::vector<int32_t>* bath_partner);

// Places the objects, room by room with priority objects first, keeping the doors clear
// (house->doors must be final), and adds their boxes to house->scene. open_a / open_b: the
// open-plan room pair, or -1.
void FurnishHouse(Rng& rng, const Layout& l, const std::vector<RoomType>& types, int32_t open_a,
                  int32_t open_b, House* house);

}  // namespace intentnav::sim::house_generation
