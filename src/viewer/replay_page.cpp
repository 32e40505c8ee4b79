// The replay page: the robot's modules and cubes, the recorded body poses and the result,
// as the JSON that web/src/replay.js reads (its header describes the format).
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

#include "adam/placement.hpp"
#include "adam/validation.hpp"
#include "adam/viewer.hpp"
#include "detail/page_writer.hpp"
#include "detail/viewer_data.hpp"

namespace adam {

using nlohmann::json;

Trajectory still_trajectory(const Placement& placement) {
  Trajectory t;
  t.cube_size_m = placement.cube_size_m;
  std::vector<std::array<double, 7>> frame;
  for (std::size_t c = 0; c < placement.cubes.size(); ++c) {
    t.body_cubes.push_back({static_cast<int>(c)});
    t.cube_local.push_back({0, 0, 0, 1, 0, 0, 0});
    const Pose& p = placement.cubes[c];
    const Eigen::Quaterniond q(p.rotation);
    frame.push_back({p.position.x(), p.position.y(), p.position.z(), q.w(), q.x(), q.y(), q.z()});
  }
  t.times_s.push_back(0.0);
  t.frames.push_back(std::move(frame));
  return t;
}

namespace detail {

json replay_json(const Replay& r) {
  const RobotSpec& robot = r.robot;
  const Trajectory& t = r.trajectory;
  const std::size_t cubes = 2 * robot.size();
  if (t.cube_local.size() != cubes)
    throw std::invalid_argument("replay: expected a trajectory of " + std::to_string(cubes) + " cubes (2 per module), got " +
                                std::to_string(t.cube_local.size()));
  if (t.frames.size() != t.times_s.size())
    throw std::invalid_argument("replay: expected one time per frame, got " + std::to_string(t.times_s.size()) +
                                " times for " + std::to_string(t.frames.size()) + " frames");
  std::vector<int> body_of(cubes, -1);
  for (std::size_t b = 0; b < t.body_cubes.size(); ++b) {
    for (int c : t.body_cubes[b]) {
      if (c < 0 || static_cast<std::size_t>(c) >= cubes || body_of[c] >= 0)
        throw std::invalid_argument("replay: expected each cube in exactly one body, got cube " + std::to_string(c) +
                                    " in body " + std::to_string(b));
      body_of[c] = static_cast<int>(b);
    }
  }
  for (std::size_t c = 0; c < cubes; ++c)
    if (body_of[c] < 0) throw std::invalid_argument("replay: expected each cube in a body, got cube " + std::to_string(c) + " in none");

  json modules = json::array();
  for (const Module& m : robot.modules()) modules.push_back({{"name", m.name}, {"kind", hinge_kind_name(hinge_kind(m.params))}});
  json cube_list = json::array();
  for (std::size_t c = 0; c < cubes; ++c) {
    json local = json::array();
    for (double v : t.cube_local[c]) local.push_back(detail::rounded(v, 6));
    cube_list.push_back({{"module", c / 2}, {"k", c % 2}, {"body", body_of[c]}, {"local", local}});
  }
  json times = json::array();
  json poses = json::array();
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    if (t.frames[f].size() != t.body_cubes.size())
      throw std::invalid_argument("replay: expected " + std::to_string(t.body_cubes.size()) + " body poses in frame " +
                                  std::to_string(f) + ", got " + std::to_string(t.frames[f].size()));
    times.push_back(detail::rounded(t.times_s[f], 4));
    json frame = json::array();
    for (const auto& pose : t.frames[f]) {
      for (int i = 0; i < 3; ++i) frame.push_back(detail::rounded(pose[i], 4));      // 0.1 mm
      for (int i = 3; i < 7; ++i) frame.push_back(detail::rounded(pose[i], 5));
    }
    poses.push_back(std::move(frame));
  }
  const SimResult& s = r.result;
  json result = {{"valid", s.valid},          {"reason", s.reason},       {"fitness", detail::rounded(s.fitness, 6)},
                 {"time_s", s.time_s},        {"energy_j", detail::rounded(s.energy_j, 3)},
                 {"head_start", s.head_start}, {"head_end", s.head_end}, {"bodies", s.bodies},
                 {"joints", s.joints},        {"has_target", s.has_target}};
  json out = {{"page", "replay"},
              {"title", r.options.title.empty() ? std::string("Adam replay") : r.options.title},
              {"camera", r.options.camera},
              {"start_time", r.options.start_time_s},
              {"cube_size", t.cube_size_m},
              {"modules", modules},
              {"cubes", cube_list},
              {"times", times},
              {"poses", poses},
              {"result", result}};
  if (t.terrain_samples > 0) {
    if (t.terrain_z.size() != static_cast<std::size_t>(t.terrain_samples) * static_cast<std::size_t>(t.terrain_samples))
      throw std::invalid_argument("replay: expected " + std::to_string(t.terrain_samples) + "^2 terrain heights, got " +
                                  std::to_string(t.terrain_z.size()));
    json z = json::array();
    for (double v : t.terrain_z) z.push_back(detail::rounded(v, 3));  // mm
    out["terrain"] = {{"samples", t.terrain_samples}, {"spacing", t.terrain_spacing_m}, {"z", z}};
  }
  if (t.has_target) out["target"] = {detail::rounded(t.target_xy[0], 4), detail::rounded(t.target_xy[1], 4)};
  return out;
}

}  // namespace detail

std::string replay_html(const Replay& replay) {
  if (replay.options.camera != "follow" && replay.options.camera != "orbit")
    throw std::invalid_argument("replay camera: expected follow or orbit, got " + replay.options.camera);
  const json data = detail::replay_json(replay);
  return detail::render_page(data["title"].get<std::string>(), data);
}

void write_replay_html(const std::string& path, const RobotSpec& robot, const Trajectory& trajectory,
                       const SimResult& result, const ReplayOptions& options) {
  detail::write_text_atomically(path, replay_html(Replay{robot, trajectory, result, options}));
}

Replay simulate_replay(const RobotSpec& robot, const SimulationOptions& options, const ReplayOptions& replay_options) {
  Replay r{robot, {}, {}, replay_options};
  SimulationOptions opt = options;
  if (opt.record_rate_hz <= 0) opt.record_rate_hz = 30.0;
  PlacementOptions po;
  po.cube_size_m = opt.cube_size_m;
  const Placement placement = place(robot, po);
  const ValidationReport check = validate(placement);
  if (!check.valid) {
    r.trajectory = still_trajectory(placement);
    r.result.reason = "self-intersecting robot: " + validation_message(robot, check);
    return r;
  }
  try {
    // Trial 0 of the evaluation protocol: settled, perturbed as evolve scored it.
    r.result = simulate_trial(robot, opt, trial_setup(opt, 0), &r.trajectory);
  } catch (const std::exception& e) {
    r.trajectory = still_trajectory(placement);
    r.result = SimResult{};
    r.result.reason = e.what();
  }
  if (r.trajectory.frames.empty()) r.trajectory = still_trajectory(placement);
  return r;
}

}  // namespace adam
