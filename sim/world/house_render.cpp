#include "intentnav/sim/world/house_render.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace intentnav::sim {
namespace {

cv::Scalar RoomColour(RoomType t) {
  switch (t) {
    case RoomType::kKitchen:
      return {150, 220, 250};
    case RoomType::kLivingRoom:
      return {170, 230, 170};
    case RoomType::kBedroom:
      return {235, 200, 170};
    case RoomType::kBathroom:
      return {240, 240, 170};
    case RoomType::kDiningRoom:
      return {200, 180, 240};
    case RoomType::kOffice:
      return {210, 210, 210};
    case RoomType::kHallway:
      return {180, 200, 215};
  }
  return {255, 255, 255};
}

cv::Scalar ObjectColour(const std::string& c) {
  // A stable colour per category from its name.
  uint32_t h = 2166136261u;
  for (char ch : c) h = (h ^ static_cast<uint8_t>(ch)) * 16777619u;
  return {static_cast<double>(40 + (h & 0x7f)), static_cast<double>(40 + ((h >> 8) & 0x7f)),
          static_cast<double>(40 + ((h >> 16) & 0x7f))};
}

}  // namespace

cv::Mat RenderHouseTopDown(const House& house, double mpp) {
  constexpr int32_t kMargin = 20, kLegendWidth = 190;
  const Eigen::Vector2d ext = house.bounds_max - house.bounds_min;
  const int32_t map_w = static_cast<int32_t>(std::ceil(ext.x() / mpp)) + 2 * kMargin;
  const int32_t map_h = static_cast<int32_t>(std::ceil(ext.y() / mpp)) + 2 * kMargin;
  const int32_t height = std::max(map_h, 40 + 22 * kNumRoomTypes);
  cv::Mat img(height, map_w + kLegendWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(
        static_cast<int32_t>(std::lround((p.x() - house.bounds_min.x()) / mpp)) + kMargin,
        map_h - 1 - kMargin -
            static_cast<int32_t>(std::lround((p.y() - house.bounds_min.y()) / mpp)));
  };
  const double s = house.cell_size;
  for (const Room& room : house.rooms) {
    for (const GridCell& c : room.cells) {
      cv::rectangle(img, px({c.i * s, c.j * s}), px({(c.i + 1) * s, (c.j + 1) * s}),
                    RoomColour(room.type), cv::FILLED);
    }
  }
  for (const Box& b : house.scene.boxes()) {
    if (b.label != "wall") continue;
    cv::rectangle(img, px(b.min.head<2>()), px(b.max.head<2>()), cv::Scalar(0, 0, 0), cv::FILLED);
  }
  for (const Door& d : house.doors) {
    if (d.open_plan) continue;
    // A thin door leaf marker across the gap.
    const Eigen::Vector2d half =
        d.wall_along_y ? Eigen::Vector2d(0.0, 0.5 * d.width) : Eigen::Vector2d(0.5 * d.width, 0.0);
    cv::line(img, px(d.centre - half), px(d.centre + half), cv::Scalar(60, 60, 200), 1);
  }
  for (const PlacedObject& o : house.objects) {
    const cv::Scalar col = ObjectColour(o.category);
    cv::rectangle(img, px(o.min), px(o.max), col, cv::FILLED);
    cv::rectangle(img, px(o.min), px(o.max), cv::Scalar(40, 40, 40), 1);
  }
  for (const PlacedObject& o : house.objects) {
    if (o.category == "picture" || o.category == "cushion") continue;
    const cv::Point c = px(0.5 * (o.min + o.max));
    int base = 0;
    const cv::Size ts = cv::getTextSize(o.category, cv::FONT_HERSHEY_SIMPLEX, 0.33, 1, &base);
    cv::putText(img, o.category, {c.x - ts.width / 2, c.y + ts.height / 2},
                cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // Room labels and the legend.
  for (const Room& room : house.rooms) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const GridCell& g : room.cells) c += Eigen::Vector2d((g.i + 0.5) * s, (g.j + 0.5) * s);
    c /= static_cast<double>(room.cells.size());
    char text[64];
    std::snprintf(text, sizeof(text), "%.1f m2", room.area);
    cv::putText(img, text, px(c) + cv::Point(-20, 0), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  }
  const int32_t lx = map_w + 10;
  cv::putText(img, "rooms", {lx, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (int32_t t = 0; t < kNumRoomTypes; ++t) {
    const int32_t y = 40 + 22 * t;
    cv::rectangle(img, {lx, y}, {lx + 16, y + 16}, RoomColour(static_cast<RoomType>(t)),
                  cv::FILLED);
    cv::rectangle(img, {lx, y}, {lx + 16, y + 16}, cv::Scalar(0, 0, 0), 1);
    cv::putText(img, RoomTypeName(static_cast<RoomType>(t)), {lx + 24, y + 13},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace intentnav::sim
