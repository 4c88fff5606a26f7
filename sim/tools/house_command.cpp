// intentnav-sim house: a procedural house, summarised, as a top-down PNG.
#include <cstdio>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_render.h"

namespace intentnav::sim::tools {

int HouseCommand(uint32_t seed, const std::string& out, double mpp) {
  const House house = GenerateHouse(seed);
  std::printf("house seed %u (split %s): %zu rooms, cell %.2f m, grid %dx%d\n", house.seed,
              SeedSplitName(SplitOfSeed(house.seed)), house.rooms.size(), house.cell_size,
              house.grid_width, house.grid_height);
  for (size_t r = 0; r < house.rooms.size(); ++r) {
    std::printf("  room %zu: %-12s %6.1f m^2\n", r, RoomTypeName(house.rooms[r].type),
                house.rooms[r].area);
  }
  size_t exterior = 0, open = 0;
  for (const Door& d : house.doors) {
    exterior += d.room_b < 0 ? 1 : 0;
    open += d.open_plan ? 1 : 0;
  }
  std::printf("doors: %zu (%zu exterior, %zu open-plan)\n", house.doors.size(), exterior, open);
  std::map<std::string, int> per_category;
  for (const PlacedObject& o : house.objects) ++per_category[o.category];
  std::printf("objects: %zu\n", house.objects.size());
  for (const auto& [cat, n] : per_category) std::printf("  %-16s %d\n", cat.c_str(), n);
  std::printf("total area: %.1f m^2\n", house.total_area);
  const cv::Mat img = RenderHouseTopDown(house, mpp);
  if (!cv::imwrite(out, img)) return Fail(Status(StatusCode::kIo, "cannot write " + out));
  std::printf("wrote %s (%dx%d)\n", out.c_str(), img.cols, img.rows);
  return 0;
}

}  // namespace intentnav::sim::tools
