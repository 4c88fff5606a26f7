// Furnishing a house: object shapes and mounts, per-room plans, placement that keeps doors
// clear and every room passable, and the objects' boxes in the scene.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "house_generation.h"

namespace intentnav::sim::house_generation {
namespace {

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

}  // namespace

void FurnishHouse(Rng& rng, const Layout& l, const std::vector<RoomType>& types, int32_t open_a,
                  int32_t open_b, House* house) {
  Placer placer{l, house->doors, {}, &house->objects, open_a, open_b};
  for (const Door& d : house->doors) {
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
  for (int32_t r = 0; r < static_cast<int32_t>(types.size()); ++r) {
    for (const PlanItem& item : PlanOf(types[r])) {
      for (int32_t k = 0; k < item.max_count; ++k) {
        if (!rng.Chance(item.chance)) break;
        if (!placer.Place(rng, item.category, r, item.chance >= 1.0 ? 300 : 60)) break;
      }
    }
  }
  for (const PlacedObject& o : house->objects) AddObjectBoxes(o, &house->scene);
}

}  // namespace intentnav::sim::house_generation
