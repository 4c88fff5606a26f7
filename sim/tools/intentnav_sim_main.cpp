// intentnav-sim: tools around the synthetic worlds.
//   intentnav-sim house --seed 7 --out house.png
#include <cstdio>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "intentnav/sim/house.h"
#include "intentnav/sim/house_render.h"

int main(int argc, char** argv) {
  using namespace intentnav::sim;
  CLI::App app{"IntentNav synthetic worlds"};
  app.require_subcommand(1);
  CLI::App* house_cmd = app.add_subcommand("house", "generate a procedural house, write a PNG");
  uint32_t seed = 0;
  std::string out = "house.png";
  double mpp = 0.02;
  house_cmd->add_option("--seed", seed, "house seed")->required();
  house_cmd->add_option("--out", out, "output PNG path");
  house_cmd->add_option("--mpp", mpp, "metres per pixel")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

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
  if (!cv::imwrite(out, img)) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 1;
  }
  std::printf("wrote %s (%dx%d)\n", out.c_str(), img.cols, img.rows);
  return 0;
}
