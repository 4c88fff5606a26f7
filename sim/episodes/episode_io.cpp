// Episode datasets as JSON with Habitat ObjectNav-like fields.
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "intentnav/sim/episodes/episode.h"

namespace intentnav::sim {
namespace {

using nlohmann::json;

json Xyz(const Eigen::Vector2d& p) { return json::array({p.x(), p.y(), 0.0}); }

// Yaw about +z as a quaternion [w, x, y, z] (Habitat stores rotations as quaternions).
json YawQuaternion(double yaw) {
  return json::array({std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw)});
}

Eigen::Vector2d ReadXy(const json& j) {
  if (!j.is_array() || j.size() != 3)
    throw json::type_error::create(302, "position must be [x, y, z]", &j);
  return Eigen::Vector2d(j.at(0).get<double>(), j.at(1).get<double>());
}

}  // namespace

Status SaveEpisodes(const std::string& path, const std::vector<Episode>& episodes) {
  json root;
  root["format"] = "intentnav-objectnav-v1";
  root["episodes"] = json::array();
  for (const Episode& e : episodes) {
    json je;
    je["episode_id"] = e.episode_id;
    je["scene_id"] = e.scene_id;
    je["house_seed"] = e.house_seed;
    je["start_position"] = Xyz(e.start_position);
    je["start_rotation"] = YawQuaternion(e.start_yaw);
    je["object_category"] = e.object_category;
    je["info"] = {{"geodesic_distance", e.geodesic_distance}, {"max_actions", e.max_actions}};
    je["goals"] = json::array();
    for (const GoalInstance& g : e.goals) {
      json jg;
      jg["object_id"] = g.instance_id;
      jg["object_category"] = g.category;
      jg["position"] = Xyz(0.5 * (g.min + g.max));
      jg["footprint_min"] = json::array({g.min.x(), g.min.y()});
      jg["footprint_max"] = json::array({g.max.x(), g.max.y()});
      jg["z_range"] = json::array({g.z_min, g.z_max});
      jg["view_points"] = json::array();
      for (const Eigen::Vector2d& v : g.view_points)
        jg["view_points"].push_back({{"agent_state", {{"position", Xyz(v)}}}});
      je["goals"].push_back(jg);
    }
    root["episodes"].push_back(je);
  }
  std::ofstream out(path);
  if (!out) return Status(StatusCode::kIo, "cannot write '" + path + "'");
  out << root.dump(1) << "\n";
  if (!out) return Status(StatusCode::kIo, "write to '" + path + "' failed");
  return Status::Ok();
}

Status LoadEpisodes(const std::string& path, std::vector<Episode>* episodes) {
  if (episodes == nullptr) return Status(StatusCode::kNullArgument, "episodes output is NULL");
  std::ifstream in(path);
  if (!in) return Status(StatusCode::kIo, "cannot open '" + path + "'");
  std::vector<Episode> loaded;
  try {
    const json root = json::parse(in);
    for (const json& je : root.at("episodes")) {
      Episode e;
      e.episode_id = je.at("episode_id").get<std::string>();
      e.scene_id = je.at("scene_id").get<std::string>();
      e.house_seed = je.at("house_seed").get<uint32_t>();
      e.start_position = ReadXy(je.at("start_position"));
      const json& q = je.at("start_rotation");
      e.start_yaw = 2.0 * std::atan2(q.at(3).get<double>(), q.at(0).get<double>());
      e.object_category = je.at("object_category").get<std::string>();
      e.geodesic_distance = je.at("info").at("geodesic_distance").get<double>();
      e.max_actions = je.at("info").at("max_actions").get<int32_t>();
      for (const json& jg : je.at("goals")) {
        GoalInstance g;
        g.instance_id = jg.at("object_id").get<int32_t>();
        g.category = jg.at("object_category").get<std::string>();
        g.min = Eigen::Vector2d(jg.at("footprint_min").at(0).get<double>(),
                                jg.at("footprint_min").at(1).get<double>());
        g.max = Eigen::Vector2d(jg.at("footprint_max").at(0).get<double>(),
                                jg.at("footprint_max").at(1).get<double>());
        g.z_min = jg.at("z_range").at(0).get<double>();
        g.z_max = jg.at("z_range").at(1).get<double>();
        for (const json& v : jg.at("view_points"))
          g.view_points.push_back(ReadXy(v.at("agent_state").at("position")));
        e.goals.push_back(std::move(g));
      }
      loaded.push_back(std::move(e));
    }
  } catch (const json::exception& ex) {
    return Status(StatusCode::kInvalidArgument, "episode file '" + path + "': " + ex.what());
  }
  *episodes = std::move(loaded);
  return Status::Ok();
}

}  // namespace intentnav::sim
