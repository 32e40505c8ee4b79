#include "adam/fidelity.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <cctype>
#include <cmath>
#include <sstream>

#include "adam/parallel.hpp"

namespace adam {

std::string key_with_unit(const std::string& key, const std::string& unit) {
  if (unit.empty()) return key;
  std::string suffix;
  for (char c : unit) {
    if (c == '/') suffix += "_per_";
    else suffix += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return key + "_" + suffix;
}

std::string fidelity_json(const FidelityReport& rep, int indent) {
  using nlohmann::json;
  json variants = json::array();
  const auto k = [&](const char* key) { return key_with_unit(key, rep.score_unit); };
  for (const FidelityVariant& v : rep.variants) {
    json one = {{"name", v.name},
                        {"dt_s", v.options.dt_s},
                        {"engine", to_string(v.options.engine)},
                        {"stepper", v.options.stepper == Stepper::Exact ? "exact" : "quick"},
                        {"iterations", v.options.quick_iterations},
                        {"valid", v.result.valid},
                        {"retention", v.retention},
                        {"passes", v.passes},
                        {"in_verdict", v.in_verdict}};
    one[k("median")] = v.median;
    one[k("q1")] = v.q1;
    one[k("q3")] = v.q3;
    one[k("min")] = v.min;
    one[k("trials")] = v.trial_scores;
    variants.push_back(one);
  }
  json out = {{"fitness", rep.fitness},
                    {"score_unit", rep.score_unit},
                    {"variants", variants},
                    {"audit", {{"motor_work_j", rep.motor_work_j},
                               {"ground_work_j", rep.ground_work_j},
                               {"worst_ground_share", rep.worst_ground_share},
                               {"unexplained_work_j", rep.unexplained_work_j},
                               {"worst_unexplained_share", rep.worst_unexplained_share},
                               {"max_penetration_m", rep.max_penetration_m},
                               {"airborne_fraction", rep.airborne_fraction},
                               {"max_body_speed_mps", rep.max_body_speed_mps},
                               {"max_excess_energy_j", rep.max_excess_energy_j},
                               {"ground_audited", rep.ground_audited}}},
                    {"trustworthy", rep.trustworthy},
                    {"reasons", rep.reasons}};
  out[k("score")] = rep.score;
  return out.dump(indent);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double retention(double held_out_median, double score) {
  if (score == 0) return held_out_median >= 0 ? 1.0 : 0.0;
  return 1.0 + (held_out_median - score) / std::fabs(score);
}

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

}  // namespace

FidelityReport check_fidelity(const RobotSpec& robot, const SimulationOptions& options, int held_out_trials, int threads,
                              const FidelityCriteria& c, const FidelityScore& score) {
  FidelityReport rep;
  rep.fitness = !score.name.empty() ? score.name : options.target_distance_m > 0 ? "progress" : "distance";
  rep.score_unit = score.unit;
  // A valid trial's score; an invalid one keeps its fitness (0, or the floor under every
  // progress), as the GA scores it (optim/fitness.cpp).
  const auto trial_score = [&](const SimResult& t) { return t.valid && score.trial ? score.trial(t) : t.fitness; };
  SimulationOptions train = options;
  train.audit = true;
  const SimulationOptions held = held_out(train, held_out_trials);

  auto variant = [&](const char* name, auto change) {
    FidelityVariant v;
    v.name = name;
    v.options = held;
    change(v.options);
    rep.variants.push_back(std::move(v));
  };
  variant("default", [](SimulationOptions&) {});
  variant("dt/2", [](SimulationOptions& o) { o.dt_s /= 2; });
  variant("dt/4", [](SimulationOptions& o) { o.dt_s /= 4; });
  // With the exact solver as the protocol's own, "exact" is the default row and iterations do
  // not apply; with QuickStep both are checks of the solver.
  if (options.stepper == Stepper::Quick && options.engine == Engine::Ode) {
    variant("exact", [](SimulationOptions& o) { o.stepper = Stepper::Exact; });
    variant("4x iterations", [](SimulationOptions& o) { o.quick_iterations *= 4; });
  }
  if (c.other_engine) {
    variant(options.engine == Engine::Ode ? "mujoco" : "ode", [](SimulationOptions& o) {
      o.engine = o.engine == Engine::Ode ? Engine::Mujoco : Engine::Ode;
    });
    rep.variants.back().in_verdict = false;
  }

  // Jobs: the training evaluation and every (variant, trial), spread over threads.
  struct Job {
    int variant;  // -1: training
    int trial;
  };
  std::vector<Job> jobs{{-1, 0}};
  for (int v = 0; v < static_cast<int>(rep.variants.size()); ++v)
    for (int k = 0; k < held_out_trials; ++k) jobs.push_back({v, k});
  std::vector<std::vector<SimResult>> trials(rep.variants.size(), std::vector<SimResult>(held_out_trials));
  parallel_for(jobs.size(), threads, [&](std::size_t i) {
    const Job& j = jobs[i];
    if (j.variant < 0) {
      rep.training = simulate(robot, train);
      return;
    }
    const SimulationOptions& o = rep.variants[j.variant].options;
    trials[j.variant][j.trial] = simulate_trial(robot, o, trial_setup(o, j.trial));
  });

  if (!score.trial || !rep.training.valid) {
    rep.score = rep.training.fitness;
  } else {
    std::vector<double> per;
    for (const SimResult& t : rep.training.trials) per.push_back(trial_score(t));
    rep.score = per.empty() ? score.trial(rep.training) : apply_statistic(rep.training.statistic, std::move(per));
  }
  if (!rep.training.valid) rep.reasons.push_back("the protocol's own evaluation is invalid: " + rep.training.reason);
  // The slack is a length: it applies to scores in metres only.
  const double slack = rep.score_unit == "m" ? c.retention_slack_cubes * options.cube_size_m : 0.0;
  for (std::size_t v = 0; v < rep.variants.size(); ++v) {
    FidelityVariant& fv = rep.variants[v];
    SimResult& agg = fv.result;
    agg = aggregate_trials(trials[v], TrialStatistic::Median);
    if (!agg.valid) agg.reason = "held-out " + agg.reason;
    std::vector<double> fit;
    for (const SimResult& t : agg.trials) fit.push_back(t.valid ? trial_score(t) : 0.0);
    fv.trial_scores.clear();
    for (const SimResult& t : agg.trials) fv.trial_scores.push_back(trial_score(t));
    fv.median = quantile(fit, 0.5);
    fv.q1 = quantile(fit, 0.25);
    fv.q3 = quantile(fit, 0.75);
    fv.min = fit.empty() ? 0.0 : *std::min_element(fit.begin(), fit.end());
    agg.fitness = fv.median;
    fv.retention = retention(fv.median, rep.score);
    const double needed = fv.in_verdict ? c.min_retention : c.min_engine_retention;
    fv.passes = agg.valid && (fv.retention >= needed || std::fabs(fv.median - rep.score) <= slack);
    if (!fv.in_verdict) continue;
    if (!agg.valid) rep.reasons.push_back(fv.name + ": " + agg.reason);
    else if (!fv.passes)
      rep.reasons.push_back(fv.name + ": held-out median " + fmt(fv.median) + " " + rep.score_unit + " keeps " +
                            fmt(fv.retention) + " of the score " + fmt(rep.score) + " " + rep.score_unit + " (at least " +
                            fmt(c.min_retention) + " needed)");
  }

  // Audit on the default variant's held-out trials.
  const FidelityVariant& d = rep.variants.front();
  rep.motor_work_j = d.result.motor_work_j;
  rep.ground_work_j = d.result.ground_work_j;
  rep.max_penetration_m = d.result.max_penetration_m;
  rep.airborne_fraction = d.result.airborne_fraction;
  rep.max_body_speed_mps = d.result.max_body_speed_mps;
  rep.max_excess_energy_j = d.result.max_excess_energy_j;
  rep.unexplained_work_j = d.result.unexplained_work_j;
  // Both engines measure the ground's work (MuJoCo's from its contact forces since the one
  // rollout), but the two energy criteria are applied to ODE's only: MuJoCo's audit is not yet
  // shown to hold through impacts (the champion: one trial "gains" 10 % of its motors' work
  // in the audit while the energy guard's excess, which needs no ground work, stays at 0.6 J),
  // and a criterion on a figure not validated would change verdicts without a finding.
  rep.ground_audited = options.engine == Engine::Ode;
  for (const SimResult& t : d.result.trials) {
    const double work = std::max(t.motor_work_j, c.ground_work_floor_j);
    if (t.ground_work_j > c.ground_work_floor_j)
      rep.worst_ground_share = std::max(rep.worst_ground_share, t.ground_work_j / work);
    if (t.unexplained_work_j > c.ground_work_floor_j)
      rep.worst_unexplained_share = std::max(rep.worst_unexplained_share, t.unexplained_work_j / work);
  }
  if (rep.ground_audited && rep.worst_unexplained_share > c.max_unexplained_share)
    rep.reasons.push_back("the robot gains energy that neither its motors nor the ground gave it: up to " +
                          fmt(100 * rep.worst_unexplained_share) + " % of the motors' positive work in a trial (at most " +
                          fmt(100 * c.max_unexplained_share) + " % allowed): an energy leak of the integrator or the joints");
  if (rep.ground_audited && rep.worst_ground_share > c.max_ground_work_share)
    rep.reasons.push_back("the ground does net positive work on the robot: up to " + fmt(100 * rep.worst_ground_share) +
                          " % of the motors' positive work in a trial (at most " + fmt(100 * c.max_ground_work_share) +
                          " % allowed): an energy leak of the contact model");
  if (rep.max_penetration_m > c.max_penetration_cubes * options.cube_size_m)
    rep.reasons.push_back("contacts penetrate the ground by up to " + fmt(rep.max_penetration_m / options.cube_size_m) +
                          " cube edges (at most " + fmt(c.max_penetration_cubes) + ")");
  if (options.dt_s > c.max_dt_s * (1 + 1e-9))
    rep.reasons.push_back("dt " + fmt(options.dt_s) + " s is above " + fmt(c.max_dt_s) +
                          " s, the largest step the convergence study found trustworthy");
  rep.trustworthy = rep.reasons.empty();
  return rep;
}

}  // namespace adam
