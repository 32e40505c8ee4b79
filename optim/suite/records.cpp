// The suite's records: runs.csv (one line per run, its curve and held-out scores), the final
// robots in robots/, fidelity.csv (the checks of those robots) and settings.json (the
// simulation options every run of the folder shares).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "adam/evolution_run.hpp"
#include "adam/suite.hpp"
#include "detail/records.hpp"

namespace adam::suite {
namespace detail {

std::string record_line(const RunRecord& r) {
  std::ostringstream o;
  o.precision(17);
  o << r.task << "," << r.method << "," << r.seed << "," << r.start_fitness << "," << r.wall_s << "," << r.status
    << ",";
  for (std::size_t i = 0; i < r.best.size(); ++i) o << (i ? ";" : "") << r.best[i];
  o << ",";
  for (std::size_t i = 0; i < r.heldout.size(); ++i) o << (i ? ";" : "") << r.heldout[i].first << "=" << r.heldout[i].second;
  return o.str();
}

/// Writes a finished run's final robot to OUT/robots/TASK_METHOD_SEED.adam, before its line
/// goes to runs.csv (a run in runs.csv always has its robot), with a comment saying what it is.
void save_robot(const std::string& out_dir, const RunRecord& r) {
  if (r.robot.empty()) return;
  std::filesystem::create_directories(out_dir + "/robots");
  std::ostringstream text;
  text.precision(6);
  text << "// adam bench suite: task " << r.task << ", method " << r.method << ", seed " << r.seed
       << "; best-so-far robot after " << r.best.size() << " evaluations, training score " << r.best.back() << " m";
  if (!r.heldout.empty()) text << ", held-out score " << r.heldout.back().second << " m";
  text << "\n" << r.robot;
  write_file_atomically(out_dir + "/robots/" + r.task + "_" + r.method + "_" + std::to_string(r.seed) + ".adam",
                        text.str());
}

std::string key(const std::string& task, const std::string& method, std::uint64_t seed) {
  return task + "|" + method + "|" + std::to_string(seed);
}

/// Throws unless settings_path (a suite's settings.json) records opt.simulation.
void check_settings(const std::string& settings_path, const SuiteOptions& opt) {
  std::ifstream in(settings_path);
  std::stringstream text;
  text << in.rdbuf();
  std::string diff;
  try {
    diff = settings_difference(text.str(), opt.simulation);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(settings_path + ": " + e.what());
  }
  if (!diff.empty())
    throw std::invalid_argument(opt.out_dir + " holds runs made with other simulation options (" + diff +
                                "); continue it with its recorded options (" + settings_path +
                                ") or give another --out");
}

}  // namespace detail

using detail::kFidelityHeader;
using detail::kRunsHeader;

std::vector<RunRecord> read_runs(const std::string& path) {
  std::vector<RunRecord> out;
  std::ifstream in(path);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && !line.empty() && line != kRunsHeader)
      throw std::invalid_argument(path + ":1: not a runs.csv with held-out scores (header '" + line.substr(0, 80) +
                                  "', expected '" + kRunsHeader +
                                  "'): a suite from before held-out scores were kept scores its runs by their luckiest "
                                  "training evaluation; give another --out");
    first = false;
    if (line.empty() || line.rfind("task,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() != 8) continue;  // a line cut by a kill: ignored, the run is redone
    RunRecord r;
    r.task = f[0];
    r.method = f[1];
    r.seed = std::stoull(f[2]);
    r.start_fitness = std::stod(f[3]);
    r.wall_s = std::stod(f[4]);
    r.status = f[5];
    std::stringstream bs(f[6]);
    for (std::string x; std::getline(bs, x, ';');) r.best.push_back(std::stod(x));
    std::stringstream hs(f[7]);
    for (std::string x; std::getline(hs, x, ';');) {
      const std::size_t eq = x.find('=');
      if (eq == std::string::npos) continue;
      r.heldout.emplace_back(std::stoi(x.substr(0, eq)), std::stod(x.substr(eq + 1)));
    }
    if (!r.best.empty() && !r.heldout.empty()) out.push_back(std::move(r));
  }
  return out;
}

namespace {

std::string fidelity_number(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

double fidelity_field(const std::string& f) { return f.empty() ? NAN : std::stod(f); }

}  // namespace

/// The fidelity.csv line of one check (the reasons last, commas in them made semicolons).
FidelityRecord detail::fidelity_record(const RunRecord& run, const FidelityReport& rep) {
  FidelityRecord f;
  f.task = run.task;
  f.method = run.method;
  f.seed = run.seed;
  f.trustworthy = rep.trustworthy;
  f.score = rep.score;
  for (const FidelityVariant& v : rep.variants) {
    if (v.name == "default") f.heldout = v.median;
    else if (v.name == "dt/2") f.dt2 = v.median;
    else if (v.name == "dt/4") f.dt4 = v.median;
    else if (!v.in_verdict) f.other_engine = v.median;
    if (v.in_verdict && !(v.retention >= f.min_retention)) f.min_retention = v.retention;
  }
  for (const std::string& r : rep.reasons) f.reasons += (f.reasons.empty() ? "" : "; ") + r;
  std::replace(f.reasons.begin(), f.reasons.end(), ',', ';');
  std::replace(f.reasons.begin(), f.reasons.end(), '\n', ' ');
  return f;
}

std::string detail::fidelity_line(const FidelityRecord& f) {
  return f.task + "," + f.method + "," + std::to_string(f.seed) + "," + (f.trustworthy ? "1" : "0") + "," +
         fidelity_number(f.score) + "," + fidelity_number(f.heldout) + "," + fidelity_number(f.dt2) + "," +
         fidelity_number(f.dt4) + "," + fidelity_number(f.other_engine) + "," + fidelity_number(f.min_retention) + "," +
         f.reasons;
}

std::vector<FidelityRecord> read_fidelity(const std::string& path) {
  std::vector<FidelityRecord> out;
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line != kFidelityHeader)
      throw std::invalid_argument(path + ":1: not a fidelity.csv (header '" + line.substr(0, 80) + "', expected '" +
                                  kFidelityHeader + "')");
    if (number == 1 || line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; f.size() < 10 && std::getline(ss, x, ',');) f.push_back(x);
    std::string reasons;
    if (f.size() == 10 && !std::getline(ss, reasons)) reasons.clear();
    if (f.size() != 10 || (f[3] != "0" && f[3] != "1")) continue;  // a line cut by a kill: checked again
    try {
      FidelityRecord r;
      r.task = f[0];
      r.method = f[1];
      r.seed = std::stoull(f[2]);
      r.trustworthy = f[3] == "1";
      r.score = std::stod(f[4]);
      r.heldout = std::stod(f[5]);
      r.dt2 = fidelity_field(f[6]);
      r.dt4 = fidelity_field(f[7]);
      r.other_engine = fidelity_field(f[8]);
      r.min_retention = fidelity_field(f[9]);
      r.reasons = reasons;
      out.push_back(std::move(r));
    } catch (const std::exception&) {  // a number cut short: checked again
    }
  }
  return out;
}

namespace {

constexpr const char* kTrialSeedRule = "run seed k uses trial seed trial_seed + k - 1";
constexpr const char* kHeldOutRule =
    "median of 8 held-out trials (held_out() of the run's trial seed) of the best-so-far solution at 1, 2, 5, 10, "
    "20, 50, ... evaluations and at the budget";

/// The command-line option of a recorded field, for messages.
std::string option_of(const std::string& key) {
  const char* flag = simulation_option_flag(key);
  return flag ? flag : key + " (--legacy-physics)";
}

}  // namespace

std::string settings_json(const SimulationOptions& simulation) {
  nlohmann::json j;
  j["simulation"] = nlohmann::json::parse(simulation_options_to_json(simulation));
  j["trial_seeds"] = kTrialSeedRule;
  j["heldout"] = kHeldOutRule;
  return j.dump(2) + "\n";
}

std::string settings_difference(const std::string& recorded, const SimulationOptions& simulation) {
  nlohmann::json was;
  try {
    was = nlohmann::json::parse(recorded);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("expected the JSON of a suite's settings: ") + e.what());
  }
  if (!was.is_object() || !was.contains("simulation") || !was["simulation"].is_object())
    throw std::invalid_argument("expected an object with \"simulation\"");
  const nlohmann::json now = nlohmann::json::parse(settings_json(simulation));
  std::string diff;
  auto add = [&diff](const std::string& what) { diff += (diff.empty() ? "" : ", ") + what; };
  if (was.value("heldout", std::string()) != now["heldout"].get<std::string>())
    add("held-out scores: recorded '" + was.value("heldout", std::string("(none: a suite from before them)")) +
        "', now '" + now["heldout"].get<std::string>() + "'");
  if (was.value("trial_seeds", std::string()) != now["trial_seeds"].get<std::string>())
    add("trial seeds: recorded '" + was.value("trial_seeds", std::string("(none)")) + "', now '" +
        now["trial_seeds"].get<std::string>() + "'");
  nlohmann::json a = was["simulation"];
  const nlohmann::json& b = now["simulation"];
  // Suites recorded before the keys named their unit call the speeds *_rps (they were rad/s).
  for (const char* old : {"max_motor_speed_rps", "max_angular_speed_rps"})
    if (a.is_object() && a.contains(old)) {
      const std::string key = std::string(old, std::strlen(old) - 3) + "rad_s";
      if (!a.contains(key)) a[key] = a[old];
      a.erase(old);
    }
  // An option newer than the recorded suite, at its default, is the physics the suite ran
  // with (an option is added with a default that keeps every old result).
  const nlohmann::json defaults = nlohmann::json::parse(settings_json(default_simulation_options()))["simulation"];
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (!a.contains(it.key()) && defaults.contains(it.key()) && defaults[it.key()] == it.value()) continue;
    const std::string recorded_value = a.contains(it.key()) ? a[it.key()].dump() : "(none)";
    if (!a.contains(it.key()) || a[it.key()] != it.value())
      add(option_of(it.key()) + ": recorded " + recorded_value + ", given " + it.value().dump());
  }
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key())) add(it.key() + ": recorded " + it.value().dump() + ", unknown now");
  return diff;
}

}  // namespace adam::suite
