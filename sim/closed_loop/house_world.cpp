#include "intentnav/sim/closed_loop/house_world.h"

namespace intentnav::sim {

Status HouseWorld::Create(uint32_t seed, const AgentBody& body, std::unique_ptr<HouseWorld>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "house world output is NULL");
  std::unique_ptr<HouseWorld> w(new HouseWorld());
  w->house_ = GenerateHouse(seed);
  INTENTNAV_RETURN_IF_ERROR(
      BuildWorldGrid(w->house_.scene, w->house_.bounds_min, w->house_.bounds_max, body, &w->grid_));
  w->appearance_ = MakeHouseAppearance(w->house_);
  w->renderer_ = std::make_unique<SceneRenderer>(w->house_.scene, w->appearance_.boxes,
                                                 w->appearance_.regions);
  *out = std::move(w);
  return Status::Ok();
}

}  // namespace intentnav::sim
