#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "adam/simulation.hpp"

namespace adam {

void write_trajectory_json(const Trajectory& t, const std::string& path) {
  nlohmann::json j;
  j["cube_size"] = t.cube_size_m;
  j["pose_format"] = "x y z qw qx qy qz";
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& cubes : t.body_cubes) {
    nlohmann::json b;
    b["cubes"] = cubes;
    nlohmann::json local = nlohmann::json::array();
    for (int c : cubes) local.push_back(t.cube_local[static_cast<std::size_t>(c)]);
    b["local"] = local;
    bodies.push_back(b);
  }
  j["bodies"] = bodies;
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t f = 0; f < t.frames.size(); ++f) frames.push_back({{"t", t.times_s[f]}, {"poses", t.frames[f]}});
  j["frames"] = frames;
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write trajectory to " + path);
  out << j.dump() << '\n';
  if (!out) throw std::runtime_error("error while writing trajectory to " + path);
}

}  // namespace adam
