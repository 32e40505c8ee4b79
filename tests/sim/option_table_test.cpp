// The one table of simulation options (adam/option_table.hpp): settings.json, the checks and
// their messages all come from it, and run folders of every age still read.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "adam/option_table.hpp"
#include "adam/simulation.hpp"

namespace adam {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

/// `o` with every table field moved off its default to another value the checks admit.
SimulationOptions moved(SimulationOptions o) {
  for (const OptionField& f : option_fields()) {
    switch (f.type) {
      case OptionType::Real: {
        double& v = o.*f.real;
        const double up = v == 0 ? 0.5 : v * 1.25;
        v = f.admits(up) || f.expected.empty() ? up : v * 0.8;
        break;
      }
      case OptionType::Integer: o.*f.integer = f.admits(o.*f.integer + 1) ? o.*f.integer + 1 : o.*f.integer - 1; break;
      case OptionType::Seed: o.*f.seed += 7; break;
      case OptionType::Switch: o.*f.on = !(o.*f.on); break;
      case OptionType::Choice: f.set_code(o, (f.code(o) + 1) % static_cast<int>(f.names.size())); break;
    }
  }
  return o;
}

TEST(OptionTable, KeysAndFlagsAreUnique) {
  std::set<std::string> keys, flags;
  for (const OptionField& f : option_fields()) {
    EXPECT_TRUE(keys.insert(f.key).second) << f.key;
    if (!f.flag.empty()) {
      EXPECT_TRUE(flags.insert(f.flag).second) << f.flag;
    }
    if (f.cli == OptionCli::Shared) {
      EXPECT_FALSE(f.help.empty()) << f.key << ": a flag without help";
    }
    EXPECT_EQ(find_option_field(f.key), &f);
  }
  EXPECT_EQ(find_option_field("no_such_option"), nullptr);
}

TEST(OptionTable, DefaultsPassTheirOwnChecks) {
  const SimulationOptions d = default_simulation_options();
  EXPECT_EQ(check_options(d), "");
  for (const OptionField& f : option_fields())
    if ((f.type == OptionType::Real || f.type == OptionType::Integer) && !f.expected.empty()) {
      EXPECT_TRUE(f.admits(f.number(d))) << f.key;
    }
}

TEST(OptionTable, EveryCheckNamesItsKeyAndRange) {
  for (const OptionField& f : option_fields()) {
    if (f.expected.empty() || (f.type != OptionType::Real && f.type != OptionType::Integer)) continue;
    SimulationOptions o = default_simulation_options();
    // Just outside the range, on whichever side has a bound.
    const double outside = std::isfinite(f.lo) ? f.lo - 1 : f.hi + 1;
    if (f.type == OptionType::Real) o.*f.real = outside;
    else o.*f.integer = static_cast<int>(outside);
    const std::string e = check_options(o);
    EXPECT_EQ(e.rfind(f.key + ": expected " + f.expected + ", got ", 0), 0u) << f.key << ": " << e;
  }
  // NaN passes no range.
  SimulationOptions o = default_simulation_options();
  o.dt_s = std::nan("");
  EXPECT_EQ(check_options(o), "dt_s: expected a step in (0, 1] s, got nan");
}

TEST(OptionTable, SettingsRoundTripEveryField) {
  const SimulationOptions o = moved(default_simulation_options());
  ASSERT_EQ(check_options(o), "");
  const json j = options_to_json(o);
  const SimulationOptions back = options_from_json(j);
  for (const OptionField& f : option_fields()) {
    if (!f.saved) continue;
    EXPECT_TRUE(j.contains(f.key)) << f.key;
    EXPECT_EQ(f.number(back), f.number(o)) << f.key;
  }
  EXPECT_EQ(back.terrain_height_m, o.terrain_height_m);  // in the terrain's text
  EXPECT_EQ(options_to_json(back), j);
  // Fields a run does not record stay the defaults.
  EXPECT_EQ(back.audit, default_simulation_options().audit);
  EXPECT_EQ(back.record_rate_hz, 0.0);
}

TEST(OptionTable, UnlimitedBoundsAreNullInJson) {
  SimulationOptions o = default_simulation_options();
  o.max_motor_torque_nm = std::numeric_limits<double>::infinity();
  o.max_energy_gain = std::numeric_limits<double>::infinity();
  const json j = options_to_json(o);
  EXPECT_TRUE(j.at("max_motor_torque_nm").is_null());
  EXPECT_TRUE(j.at("max_energy_gain").is_null());
  EXPECT_TRUE(std::isinf(options_from_json(j).max_motor_torque_nm));
}

// A folder of the first release records only what that release had: it resumes with the
// physics it was made with (every contact, no actuator limits, no settling, one trial, the
// mean, ODE, no energy guard) and reads the keys of its day (*_rps).
TEST(OptionTable, OldRunFoldersResumeWithTheirPhysics) {
  json old = options_to_json(default_simulation_options());
  for (const char* newer : {"engine", "mujoco_integrator", "mujoco_substeps", "ground_contacts", "control_hz",
                            "contact_max_correcting_vel", "contact_surface_layer", "max_motor_torque_nm",
                            "max_motor_speed_rad_s", "settle_s", "trials", "trial_seed", "statistic", "trial_yaw_deg",
                            "trial_drop_m", "trial_friction", "target_distance_m", "target_bearing_deg", "sensor_noise",
                            "motor_noise_deg", "terrain", "max_energy_gain", "energy_gain_slack"})
    old.erase(newer);
  old["max_angular_speed_rps"] = old.at("max_angular_speed_rad_s");
  old.erase("max_angular_speed_rad_s");
  old["max_motor_speed_rps"] = 2.5;
  const SimulationOptions o = options_from_json(old);
  EXPECT_EQ(o.engine, Engine::Ode);
  EXPECT_FALSE(o.reduce_ground_contacts);
  EXPECT_TRUE(std::isinf(o.max_motor_torque_nm));
  EXPECT_EQ(o.max_motor_speed_rad_s, 2.5);
  EXPECT_EQ(o.max_angular_speed_rad_s, default_simulation_options().max_angular_speed_rad_s);
  EXPECT_EQ(o.settle_s, 0.0);
  EXPECT_EQ(o.trials, 1);
  EXPECT_EQ(o.statistic, TrialStatistic::Mean);
  EXPECT_EQ(o.trial_yaw_deg, 0.0);
  EXPECT_EQ(o.trial_drop_m, 0.0);
  EXPECT_TRUE(std::isinf(o.max_energy_gain));
  EXPECT_EQ(o.control_hz, default_simulation_options().control_hz);
  EXPECT_EQ(o.terrain, TerrainKind::Flat);
  // A key every release wrote is required.
  old.erase("dt_s");
  EXPECT_THROW(options_from_json(old), json::exception);
}

TEST(OptionTable, BadChoicesNameTheirKey) {
  json j = options_to_json(default_simulation_options());
  j["stepper"] = "fast";
  try {
    options_from_json(j);
    FAIL() << "a stepper 'fast' was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "settings: stepper: expected quick or exact, got fast");
  }
  SimulationOptions o = default_simulation_options();
  EXPECT_THROW(find_option_field("engine")->set_text(o, "bullet"), std::invalid_argument);
  find_option_field("terrain")->set_text(o, "rough:0.6");
  EXPECT_EQ(o.terrain, TerrainKind::Rough);
  EXPECT_EQ(o.terrain_height_m, 0.6);
}

// Every settings.json committed under papers/ (run folders of many ages) reads, and one in
// today's format writes back exactly as it was recorded.
TEST(OptionTable, CommittedRunFoldersRead) {
  int read = 0, current = 0;
  for (const auto& e : fs::recursive_directory_iterator(ADAM_PAPERS_DIR)) {
    if (e.path().filename() != "settings.json") continue;
    std::ifstream in(e.path());
    const json s = json::parse(in);
    if (!s.contains("simulation")) continue;
    const json& recorded = s.at("simulation");
    const SimulationOptions o = options_from_json(recorded);
    EXPECT_EQ(check_options(o), "") << e.path();
    ++read;
    // Today's format: every key it writes is in the record (older ones lack some or spell
    // them as they were then, *_rps).
    const json written = options_to_json(o);
    bool today = recorded.size() == written.size();
    for (const auto& [key, value] : written.items()) today = today && recorded.contains(key);
    if (today) {
      EXPECT_EQ(written, recorded) << e.path();
      ++current;
    }
  }
  EXPECT_GT(read, 10);
  EXPECT_GT(current, 0);
}

}  // namespace
}  // namespace adam
