// The convergence study behind the simulation defaults (docs/simulation.md, "Convergence
// study"): every robot (files and random valid robots) under every configuration through
// check_fidelity(), and a summary per configuration.
//
//   adam_fidelity_study [--random N] [--seed S] [--held K] [--time T] [--threads W]
//                       [--config NAME:key=value,key=value ...]... [FILE ...]
// Keys: dt, iterations, exact (0/1), erp, cfm, cmcv (max correcting velocity, m/s), layer,
// torque, speed, settle, trials, legacy (0/1), statistic (mean|median|min), mu.
// Without --config: "default" only.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "adam/fidelity.hpp"
#include "adam/genetic_operators.hpp"
#include "adam/script.hpp"

namespace {

using namespace adam;

struct Config {
  std::string name;
  SimulationOptions options;
};

Config parse_config(const std::string& text) {
  Config c;
  c.options = default_simulation_options();
  const auto colon = text.find(':');
  c.name = text.substr(0, colon);
  if (colon == std::string::npos) return c;
  std::stringstream ss(text.substr(colon + 1));
  std::string kv;
  const double inf = std::numeric_limits<double>::infinity();
  while (std::getline(ss, kv, ',')) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("config " + c.name + ": expected key=value, got " + kv);
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    const double x = v == "inf" ? inf : std::atof(v.c_str());
    SimulationOptions& o = c.options;
    if (k == "dt") o.dt_s = x;
    else if (k == "iterations") o.quick_iterations = static_cast<int>(x);
    else if (k == "exact") o.stepper = x != 0 ? Stepper::Exact : Stepper::Quick;
    else if (k == "erp") o.contact_erp = x;
    else if (k == "cfm") o.contact_cfm = x;
    else if (k == "cmcv") o.contact_max_correcting_vel = x;
    else if (k == "layer") o.contact_surface_layer = x;
    else if (k == "torque") o.max_motor_torque_nm = x;
    else if (k == "speed") o.max_motor_speed_rad_s = x;
    else if (k == "settle") o.settle_s = x;
    else if (k == "trials") o.trials = static_cast<int>(x);
    else if (k == "mu") o.friction = x;
    else if (k == "statistic") o.statistic = parse_trial_statistic(v);
    else if (k == "legacy" && x != 0) {
      o.max_motor_torque_nm = o.max_motor_speed_rad_s = inf;
      o.settle_s = 0;
      o.trials = 1;
      o.trial_yaw_deg = o.trial_drop_m = 0;
    } else if (k != "legacy") throw std::invalid_argument("config " + c.name + ": unknown key " + k);
  }
  return c;
}

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

}  // namespace

int main(int argc, char** argv) {
  int random = 0, held = 8, threads = 0;
  std::uint64_t seed = 1;
  double time_s = 10;
  std::vector<std::string> configs, files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "adam_fidelity_study: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--random") random = std::atoi(next().c_str());
    else if (a == "--seed") seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--held") held = std::atoi(next().c_str());
    else if (a == "--time") time_s = std::atof(next().c_str());
    else if (a == "--threads") threads = std::atoi(next().c_str());
    else if (a == "--config") configs.push_back(next());
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "usage: adam_fidelity_study [--random N] [--seed S] [--held K] [--time T] [--threads W] "
                           "[--config NAME:key=value,...]... [FILE ...]\n");
      return 2;
    } else files.push_back(a);
  }
  if (configs.empty()) configs.push_back("default");
  std::vector<std::pair<std::string, RobotSpec>> robots;
  try {
    for (const std::string& f : files) robots.emplace_back(f, load_robot(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adam_fidelity_study: %s\n", e.what());
    return 1;
  }
  const std::vector<RobotSpec> rnd = valid_random_robots(random, seed);
  for (std::size_t i = 0; i < rnd.size(); ++i) robots.emplace_back("random" + std::to_string(i), rnd[i]);

  std::printf("%-10s %-28s %8s %7s | %6s %6s %6s %6s %6s | %8s %7s %6s %8s\n", "config", "robot", "score_m", "min_ret",
              "dflt", "dt/2", "dt/4", "exact", "4xit", "ground%", "pen_mm", "air%", "eval_ms");
  for (const std::string& text : configs) {
    Config c;
    try {
      c = parse_config(text);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "adam_fidelity_study: %s\n", e.what());
      return 2;
    }
    c.options.time_s = time_s;
    std::vector<double> min_ret, ground, pen, wall;
    int trusted = 0, moving = 0, moving_kept = 0;
    for (const auto& [name, robot] : robots) {
      const FidelityReport r = check_fidelity(robot, c.options, held, threads);
      double mr = std::numeric_limits<double>::infinity();
      for (const FidelityVariant& v : r.variants) mr = std::min(mr, v.retention);
      const double ms = 1000 * r.training.wall_time_s;
      std::string rets;
      for (const char* n : {"default", "dt/2", "dt/4", "exact", "4x iterations"}) {
        char b[16] = "     -";
        for (const FidelityVariant& v : r.variants)
          if (v.name == n) std::snprintf(b, sizeof b, " %6.3f", v.retention);
        rets += b;
      }
      std::printf("%-10s %-28s %8.3f %7.3f |%s | %8.2f %7.1f %6.1f %8.1f%s\n", c.name.c_str(),
                  name.substr(name.size() > 28 ? name.size() - 28 : 0).c_str(), r.score, mr, rets.c_str(),
                  100 * r.worst_ground_share, 1000 * r.max_penetration_m, 100 * r.airborne_fraction, ms,
                  r.trustworthy ? "" : "  (not trustworthy)");
      std::fflush(stdout);
      min_ret.push_back(mr);
      ground.push_back(100 * r.worst_ground_share);
      pen.push_back(1000 * r.max_penetration_m);
      wall.push_back(ms);
      trusted += r.trustworthy;
      if (r.score >= 0.5 * c.options.cube_size_m) {
        ++moving;
        moving_kept += mr >= 0.8;
      }
    }
    std::printf("SUMMARY %-14s robots %zu trustworthy %d | moving (score >= half a cube) %d, min retention >= 0.8: %d | "
                "median min-retention %.3f, median worst ground %% %.2f, median penetration %.1f mm, median eval %.1f ms\n",
                c.name.c_str(), robots.size(), trusted, moving, moving_kept, median(min_ret), median(ground), median(pen),
                median(wall));
    std::fflush(stdout);
  }
  return 0;
}
