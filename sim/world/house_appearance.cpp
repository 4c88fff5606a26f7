#include "intentnav/sim/world/house_appearance.h"

#include <algorithm>
#include <cmath>

namespace intentnav::sim {
namespace {

struct RoomLook {
  Material floor, wall;
};

// Characteristic looks per room type (RoomType order).
const RoomLook kRoomLooks[kNumRoomTypes] = {
    {{{205, 198, 186}, Pattern::kTiles, 0.30f},
     {{232, 222, 172}, Pattern::kPlain, 0.3f}},  // kitchen
    {{{152, 106, 70}, Pattern::kPlanks, 0.15f},
     {{214, 198, 172}, Pattern::kPlain, 0.3f}},  // living room
    {{{150, 128, 160}, Pattern::kCarpet, 0.3f},
     {{178, 198, 222}, Pattern::kPlain, 0.3f}},  // bedroom
    {{{226, 234, 240}, Pattern::kTiles, 0.15f},
     {{222, 238, 238}, Pattern::kTiles, 0.20f}},  // bathroom
    {{{118, 80, 56}, Pattern::kPlanks, 0.12f}, {{198, 214, 182}, Pattern::kPlain, 0.3f}},  // dining
    {{{128, 128, 134}, Pattern::kCarpet, 0.3f},
     {{226, 226, 226}, Pattern::kStripes, 0.4f}},  // office
    {{{186, 160, 120}, Pattern::kPlanks, 0.18f},
     {{236, 230, 218}, Pattern::kPlain, 0.3f}},  // hallway
};

uint32_t Mix(uint32_t a, uint32_t b) {
  uint32_t h = a * 0x9E3779B1u ^ (b + 0x632BE5ABu) * 0x85EBCA77u;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  return h ^ (h >> 16);
}

// Per-house variation: brightness +-8 % and a small shift per channel, deterministic.
Material Vary(Material m, uint32_t h) {
  const double gain = 0.92 + 0.16 * ((h & 255) / 255.0);
  for (int c = 0; c < 3; ++c) {
    const int shift = static_cast<int>((h >> (8 + 6 * c)) & 15) - 8;
    m.rgb[c] = static_cast<uint8_t>(std::clamp(static_cast<int>(m.rgb[c] * gain) + shift, 0, 255));
  }
  return m;
}

Material CategoryMaterial(const std::string& c) {
  if (c == "chair" || c == "stool" || c == "seating") return {{170, 90, 40}, Pattern::kPlain, 0.3f};
  if (c == "bed") return {{235, 235, 245}, Pattern::kPlain, 0.3f};
  if (c == "plant") return {{40, 150, 50}, Pattern::kCarpet, 0.3f};
  if (c == "toilet" || c == "sink" || c == "bathtub")
    return {{250, 250, 252}, Pattern::kPlain, 0.3f};
  if (c == "tv_monitor") return {{20, 20, 25}, Pattern::kPlain, 0.3f};
  if (c == "sofa" || c == "cushion") return {{60, 80, 150}, Pattern::kCarpet, 0.3f};
  if (c == "table" || c == "desk") return {{130, 85, 45}, Pattern::kPlanks, 0.10f};
  if (c == "cabinet" || c == "chest_of_drawers" || c == "dresser")
    return {{160, 120, 80}, Pattern::kStripes, 0.25f};
  if (c == "counter") return {{90, 90, 95}, Pattern::kTiles, 0.5f};
  if (c == "fridge") return {{210, 212, 215}, Pattern::kPlain, 0.3f};
  if (c == "shower") return {{180, 210, 225}, Pattern::kTiles, 0.10f};
  if (c == "fireplace") return {{140, 50, 40}, Pattern::kTiles, 0.2f};
  if (c == "picture") return {{200, 60, 120}, Pattern::kPlain, 0.3f};
  if (c == "towel" || c == "clothes") return {{230, 160, 60}, Pattern::kCarpet, 0.3f};
  if (c == "gym_equipment") return {{50, 50, 50}, Pattern::kStripes, 0.1f};
  return {{150, 150, 150}, Pattern::kPlain, 0.3f};
}

}  // namespace

int32_t CategoryId(const std::string& category) {
  const auto& cats = HouseObjectCategories();
  const auto it = std::find(cats.begin(), cats.end(), category);
  return it == cats.end() ? 0 : static_cast<int32_t>(it - cats.begin()) + 1;
}

HouseAppearance MakeHouseAppearance(const House& house) {
  HouseAppearance look;
  const auto& boxes = house.scene.boxes();
  look.boxes.resize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    BoxAppearance& a = look.boxes[i];
    if (b.label == "wall") continue;  // structure: painted by the room it faces
    a.painted_by_room = false;
    a.material = Vary(CategoryMaterial(b.label),
                      Mix(house.seed, static_cast<uint32_t>(CategoryId(b.label))));
    // The object this box belongs to: same category, footprint containing the box centre.
    const Eigen::Vector2d c = 0.5 * (b.min.head<2>() + b.max.head<2>());
    for (const PlacedObject& o : house.objects) {
      if (o.category == b.label && (c.array() >= o.min.array() - 1e-6).all() &&
          (c.array() <= o.max.array() + 1e-6).all()) {
        a.instance_id = o.instance_id;
        a.category_id = CategoryId(o.category);
        break;
      }
    }
    // Boxes of no placed object (a tv stand) keep instance 0 and category 0.
  }
  RegionMap& r = look.regions;
  r.resolution = 0.1;
  r.x0 = house.bounds_min.x();
  r.y0 = house.bounds_min.y();
  r.width = static_cast<int32_t>(std::ceil((house.bounds_max.x() - r.x0) / r.resolution));
  r.height = static_cast<int32_t>(std::ceil((house.bounds_max.y() - r.y0) / r.resolution));
  r.region.assign(static_cast<std::size_t>(r.width) * r.height, -1);
  for (int32_t j = 0; j < r.height; ++j) {
    for (int32_t i = 0; i < r.width; ++i) {
      const Eigen::Vector2d p(r.x0 + (i + 0.5) * r.resolution, r.y0 + (j + 0.5) * r.resolution);
      r.region[static_cast<std::size_t>(j) * r.width + i] = static_cast<int16_t>(house.RoomAt(p));
    }
  }
  for (std::size_t k = 0; k < house.rooms.size(); ++k) {
    const RoomLook& rl = kRoomLooks[static_cast<int>(house.rooms[k].type)];
    const uint32_t h = Mix(house.seed, static_cast<uint32_t>(house.rooms[k].type) + 101u);
    r.floor.push_back(Vary(rl.floor, h));
    r.wall.push_back(Vary(rl.wall, h ^ 0xABCDu));
  }
  return look;
}

}  // namespace intentnav::sim
