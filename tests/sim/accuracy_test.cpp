// `adam bench accuracy` on worm5 with a short window and one trial: the rows' structure,
// the references' zero error, convergence of ODE's exact solver, and the JSON's fields.
// Timings are never asserted (only that they are positive).
#include "adam/accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "adam/sim_measure.hpp"

namespace adam::bench {
namespace {

const AccuracyReport& worm5_report() {
  static const AccuracyReport report = run_accuracy({{"worm5", worm(5)}}, 0.5, 1);
  return report;
}

const AccuracyRow* find_row(const AccuracyReport& r, const std::string& engine, const std::string& config, double dt) {
  for (const auto& row : r.rows)
    if (row.engine == engine && row.config == config && row.dt_s == dt && !row.reference) return &row;
  return nullptr;
}

TEST(BenchAccuracy, EveryConfigurationHasARow) {
  const AccuracyReport& r = worm5_report();
  ASSERT_EQ(r.rows.size(), accuracy_configs().size());
  int defaults = 0;
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.robot, "worm5");
    EXPECT_EQ(row.modules, 5);
    defaults += row.is_default;
  }
  EXPECT_EQ(defaults, 1);
  const AccuracyRow* def = find_row(r, "ode", "exact", 0.01);
  ASSERT_NE(def, nullptr);
  EXPECT_TRUE(def->is_default);
}

TEST(BenchAccuracy, ErrorsFiniteAndCostsPositive) {
  for (const auto& row : worm5_report().rows) {
    const std::string what = row.engine + " " + row.config + " dt " + std::to_string(row.dt_s);
    // Every ODE configuration and MuJoCo's implicit integrator run through; a row that does
    // not (MuJoCo's rk4 can trip the energy guard) says why and has no error.
    if (row.engine == "ode" || row.config == "implicit") {
      EXPECT_TRUE(row.valid) << what << ": " << row.reason;
    }
    if (row.valid) {
      EXPECT_TRUE(std::isfinite(row.error)) << what;
      EXPECT_GE(row.error, 0.0) << what;
      EXPECT_TRUE(std::isfinite(row.fitness_error)) << what;
      EXPECT_GE(row.fitness_error, 0.0) << what;
      EXPECT_EQ(row.invalid_trials, 0) << what;
    } else {
      EXPECT_TRUE(std::isnan(row.error)) << what;
      EXPECT_FALSE(row.reason.empty()) << what;
      EXPECT_GT(row.invalid_trials, 0) << what;
    }
    EXPECT_GT(row.steps_per_s, 0.0) << what;
    EXPECT_GT(row.wall_s_per_sim_s, 0.0) << what;
    EXPECT_GT(row.cpu_s_per_sim_s, 0.0) << what;
  }
}

TEST(BenchAccuracy, ThreadsDoNotChangeTheResults) {
  const AccuracyReport& one = worm5_report();
  const AccuracyReport two = run_accuracy({{"worm5", worm(5)}}, 0.5, 1, {}, 2);
  ASSERT_EQ(one.rows.size(), two.rows.size());
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].valid, two.rows[i].valid) << i;
    if (one.rows[i].valid) {
      EXPECT_EQ(one.rows[i].error, two.rows[i].error) << i;
      EXPECT_EQ(one.rows[i].fitness_error, two.rows[i].fitness_error) << i;
    }
    EXPECT_EQ(one.rows[i].steps, two.rows[i].steps) << i;
  }
}

TEST(BenchAccuracy, ReferencesHaveZeroError) {
  int references = 0;
  for (const auto& row : worm5_report().rows) {
    if (!row.reference) continue;
    ++references;
    EXPECT_EQ(row.error, 0.0) << row.engine;
    EXPECT_EQ(row.fitness_error, 0.0) << row.engine;
  }
  EXPECT_EQ(references, 2);  // one per engine
}

TEST(BenchAccuracy, ExactSolverConvergesWithTheStep) {
  const AccuracyReport& r = worm5_report();
  const AccuracyRow* coarse = find_row(r, "ode", "exact", 0.01);
  const AccuracyRow* fine = find_row(r, "ode", "exact", 0.005);
  ASSERT_NE(coarse, nullptr);
  ASSERT_NE(fine, nullptr);
  EXPECT_LE(fine->error, coarse->error + 1e-3) << "dt 0.005: " << fine->error << ", dt 0.01: " << coarse->error;
}

TEST(BenchAccuracy, JsonHasTheFields) {
  const AccuracyReport& r = worm5_report();
  const nlohmann::json j = nlohmann::json::parse(accuracy_json(r));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), r.rows.size());
  for (const auto& row : j) {
    for (const char* key : {"robot", "modules", "engine", "config", "dt", "error", "fitness_error", "steps_per_s",
                            "wall_s_per_sim_s", "valid", "reference", "default", "default_on_front",
                            "speedup_vs_mujoco_at_equal_accuracy"})
      EXPECT_TRUE(row.contains(key)) << key;
    EXPECT_TRUE(row.contains("cpu_s_per_sim_s"));
    if (row["valid"].get<bool>()) {
      EXPECT_TRUE(row["error"].is_number() && row["fitness_error"].is_number()) << row.dump();
    } else {
      EXPECT_TRUE(row["error"].is_null() && row["fitness_error"].is_null() && row["reason"].is_string()) << row.dump();
    }
    EXPECT_TRUE(row["steps_per_s"].is_number());
    EXPECT_TRUE(row["default_on_front"].is_boolean());
    EXPECT_TRUE(row["speedup_vs_mujoco_at_equal_accuracy"].is_null());  // worm5 has < 20 modules
  }
}

TEST(BenchAccuracy, InvalidRowsAreNullInJson) {
  AccuracyReport r;
  r.time_s = 1;
  r.trials = 1;
  AccuracyRow row;
  row.robot = "x";
  row.modules = 1;
  row.engine = "ode";
  row.config = "exact";
  row.dt_s = 0.01;
  row.is_default = true;
  row.valid = false;
  row.invalid_trials = 1;
  row.reason = "trial 0: \"blow-up\"";
  row.error = row.fitness_error = row.median_fitness_m = std::nan("");
  row.steps_per_s = 100;
  row.wall_s_per_sim_s = 1;
  r.rows.push_back(row);
  r.summaries = summarize_accuracy(r.rows);
  const nlohmann::json j = nlohmann::json::parse(accuracy_json(r));
  ASSERT_EQ(j.size(), 1u);
  EXPECT_TRUE(j[0]["error"].is_null());
  EXPECT_TRUE(j[0]["fitness_error"].is_null());
  EXPECT_FALSE(j[0]["valid"].get<bool>());
  EXPECT_EQ(j[0]["reason"], "trial 0: \"blow-up\"");
  EXPECT_NE(accuracy_text(r).find("invalid"), std::string::npos);
}

TEST(BenchAccuracy, ParetoFrontAndEqualAccuracy) {
  // Synthetic rows of a 20-module robot: the default (error 0.1, cost 1), an ODE row that
  // dominates it, and two MuJoCo rows of which the cheaper accurate one counts.
  auto make = [](const std::string& engine, const std::string& config, double dt, double error, double cost) {
    AccuracyRow r;
    r.robot = "w";
    r.modules = 20;
    r.engine = engine;
    r.config = config;
    r.dt_s = dt;
    r.valid = true;
    r.error = error;
    r.wall_s_per_sim_s = cost;
    r.is_default = engine == "ode" && config == "exact" && dt == 0.01;
    return r;
  };
  std::vector<AccuracyRow> rows = {make("ode", "exact", 0.01, 0.1, 1.0), make("mujoco", "implicit", 0.01, 0.5, 0.2),
                                   make("mujoco", "rk4", 0.005, 0.05, 3.0), make("mujoco", "implicit", 0.0025, 0.09, 4.0)};
  auto s = summarize_accuracy(rows);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].default_on_front);
  ASSERT_TRUE(s[0].mujoco_match);
  EXPECT_EQ(s[0].mujoco_match_config, "rk4");
  EXPECT_DOUBLE_EQ(s[0].speedup_vs_mujoco, 3.0);
  rows.push_back(make("ode", "quick it10", 0.005, 0.08, 0.9));
  s = summarize_accuracy(rows);
  EXPECT_FALSE(s[0].default_on_front);
  rows = {make("ode", "exact", 0.01, 0.1, 1.0), make("mujoco", "implicit", 0.01, 0.5, 0.2)};
  s = summarize_accuracy(rows);
  EXPECT_FALSE(s[0].mujoco_match);
  AccuracyReport report;
  report.time_s = 2;
  report.trials = 4;
  report.rows = rows;
  report.summaries = s;
  EXPECT_NE(accuracy_text(report).find("none"), std::string::npos);
}

TEST(BenchAccuracy, SvgHasOnePanelPerRobot) {
  const std::string svg = accuracy_svg(worm5_report());
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("worm5"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(BenchAccuracy, RejectsBadArguments) {
  EXPECT_THROW(run_accuracy({{"worm5", worm(5)}}, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(run_accuracy({{"worm5", worm(5)}}, 0.5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace adam::bench
