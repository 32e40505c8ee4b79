// Private to adam_suite: the files of a results folder as the suite's own files use them
// (records.cpp writes and reads them; run_one.cpp, run_suite.cpp and the report share them).
#pragma once

#include <cstdint>
#include <string>

#include "adam/fidelity.hpp"
#include "adam/refine.hpp"
#include "adam/suite.hpp"

namespace adam::suite::detail {

/// The refinement options of one run of `task` with run seed `seed`: the shared simulation
/// options with the task's time, target and terrain, and run_trial_seed()'s trials.
RefineOptions base_options(const Task& task, std::uint64_t seed, const SimulationOptions& simulation);

/// The header of runs.csv; a file with another one is from before held-out scores.
inline constexpr const char* kRunsHeader = "task,method,seed,start_fitness,wall_s,status,best_per_evaluation,heldout";
/// The header of fidelity.csv.
inline constexpr const char* kFidelityHeader =
    "task,method,seed,trustworthy,score,heldout,dt2,dt4,other_engine,min_retention,reasons";

/// The runs.csv line of a run (17 significant digits).
std::string record_line(const RunRecord& r);
/// Writes a finished run's final robot to OUT/robots/TASK_METHOD_SEED.adam, before its line
/// goes to runs.csv (a run in runs.csv always has its robot), with a comment saying what it is.
void save_robot(const std::string& out_dir, const RunRecord& r);
/// The key of a (task, method, seed) in the sets of runs done.
std::string key(const std::string& task, const std::string& method, std::uint64_t seed);

/// The fidelity.csv record of one check (the reasons last, commas in them made semicolons).
FidelityRecord fidelity_record(const RunRecord& run, const FidelityReport& rep);
/// The fidelity.csv line of a record.
std::string fidelity_line(const FidelityRecord& f);

/// Throws unless settings_path (a suite's settings.json) records opt.simulation.
void check_settings(const std::string& settings_path, const SuiteOptions& opt);

}  // namespace adam::suite::detail
