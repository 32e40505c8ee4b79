// `adam bench sim`'s rows as the command prints them: a JSON array (--json) or a table.
#include <cstdarg>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "adam/sim_measure.hpp"

namespace adam::bench {
namespace {

/// Appends printf-formatted text.
void appendf(std::string& text, const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::vector<char> buf(static_cast<std::size_t>(n) + 1);
  std::vsnprintf(buf.data(), buf.size(), format, again);
  va_end(again);
  text.append(buf.data(), static_cast<std::size_t>(n));
}

}  // namespace

std::string sim_bench_json(const std::vector<SimBenchRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows)
    out.push_back({{"robot", r.robot},
                   {"modules", r.modules},
                   {"bodies", r.bodies},
                   {"joints", r.joints},
                   {"dt_s", r.dt_s},
                   {"dt", r.dt_s},  // the old name of dt_s, kept for scripts written against it
                   {"steps", r.steps},
                   {"adam_steps_per_s", r.adam_steps_per_s},
                   {"raw_ode_steps_per_s", r.raw_ode_steps_per_s},
                   {"mujoco_steps_per_s", r.mujoco_steps_per_s},
                   {"adam_rtf", r.adam_steps_per_s * r.dt_s},
                   {"raw_ode_rtf", r.raw_ode_steps_per_s * r.dt_s},
                   {"mujoco_rtf", r.mujoco_steps_per_s * r.dt_s},
                   {"overhead_ratio", r.overhead_ratio()},
                   {"adam_over_mujoco", r.adam_over_mujoco()},
                   {"adam_displacement_m", r.adam_displacement_m},
                   {"raw_ode_displacement_m", r.raw_ode_displacement_m},
                   {"mujoco_displacement_m", r.mujoco_displacement_m},
                   {"adam_contacts_per_step", r.adam_contacts_per_step},
                   {"raw_ode_contacts_per_step", r.raw_ode_contacts_per_step},
                   {"mujoco_contacts_per_step", r.mujoco_contacts_per_step}});
  return out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string sim_bench_text(const std::vector<SimBenchRow>& rows, int steps, int repeats) {
  std::string text;
  appendf(text, "%-10s %7s %6s %12s %12s %12s %8s %9s %9s %7s %7s %7s %6s %6s %6s\n", "robot", "modules", "bodies",
                "adam_st/s", "raw_ode_st/s", "mujoco_st/s", "adam_rtf", "overhead", "adam/mjc", "adam_m", "raw_m",
                "mjc_m", "adam_c", "raw_c", "mjc_c");
  for (const auto& r : rows)
    appendf(text, "%-10s %7d %6d %12.0f %12.0f %12.0f %8.1f %9.3f %9.2f %7.2f %7.2f %7.2f %6.1f %6.1f %6.1f\n",
                  r.robot.c_str(), r.modules, r.bodies, r.adam_steps_per_s, r.raw_ode_steps_per_s,
                  r.mujoco_steps_per_s, r.adam_steps_per_s * r.dt_s, r.overhead_ratio(), r.adam_over_mujoco(),
                  r.adam_displacement_m, r.raw_ode_displacement_m, r.mujoco_displacement_m,
                  r.adam_contacts_per_step, r.raw_ode_contacts_per_step, r.mujoco_contacts_per_step);
  appendf(text, "dt = %g s, %d steps per run; rates in steps per second of thread CPU time (best of %d, runs "
                "interleaved); overhead = raw ODE steps/s over Adam's; adam/mjc = Adam steps/s over MuJoCo's; "
                "*_m = distance travelled by cube 0 in one run; *_c = contacts per step; all three on QuickStep with the "
                "seed's motor law and no servo limits\n",
                rows.empty() ? 0.0 : rows[0].dt_s, steps, repeats);
  return text;
}

}  // namespace adam::bench
