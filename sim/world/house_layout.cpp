// The house layout: footprint, rooms grown on the cell grid, room types by rules.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <vector>

#include "house_generation.h"

namespace intentnav::sim::house_generation {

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
}  // namespace intentnav::sim::house_generation
