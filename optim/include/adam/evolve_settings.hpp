// adam evolve's options as a run's settings: the one place that turns what the command line
// (src/cli/cmd_evolve.cpp) and adam.evolve (src/python/search.cpp) are given into
// RunSettings, so that both make the same run of the same options and refuse the same
// combinations with the same messages, each naming the command's flag.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "adam/evolution_run.hpp"

namespace adam {

/// The values of adam evolve's options that are not RunSettings fields as given (words,
/// comma-separated lists, a seed robot), and which options were given: the settings of a
/// new run depend on both (e.g. --evals without --generations lifts the generation limit).
/// The other options (--pop, --seed, the simulation, ...) are set in RunSettings directly.
struct EvolveChoices {
  std::int64_t generations = RunSettings{}.generations;  ///< --generations
  int threads = 0;                       ///< --threads
  std::string archive = "grid";          ///< --archive: grid or cvt
  std::string mutate = "children";       ///< --mutate: children or all
  std::string features;                  ///< --features, comma-separated (empty: the archive's default)
  std::string bins;                      ///< --bins, comma-separated whole numbers (empty: each feature's own)
  std::string invalid = "retry";         ///< --invalid: retry or random
  std::vector<std::string> ranges;       ///< --range NAME=LO:HI, each
  std::string evolve;                    ///< --evolve: the parameters that alone evolve (empty: everything)
  std::string controller;                ///< --controller of random robots (empty: sine, or the seed robot's)
  std::string from_file;                 ///< --from: the seed robot's name (empty: no seed robot)
  /// Reads the seed robot (with from_file): called only once the other choices are known to
  /// make a run, so that a usage error is reported before anything of the file.
  std::function<RobotSpec()> seed_robot;
  std::set<std::string> given;           ///< the flags given, by name: "--evals", "--fitness", "--refine-top", ...
};

/// Completes `s` (holding the directly set options) with `c`. Throws std::invalid_argument
/// naming the flag for a value or a combination that makes no run ("--bins needs --archive
/// grid"), ValidationError for an invalid seed robot, and what seed_robot throws.
void complete_run_settings(RunSettings& s, const EvolveChoices& c);

/// "a,b,c" -> {"a", "b", "c"}: spaces around entries dropped, an empty entry refused
/// (std::invalid_argument).
std::vector<std::string> split_list(const std::string& text);

/// The range of a numeric option of adam evolve: the command line checks it, and adam.evolve
/// with the same bounds.
template <class T>
struct OptionBounds {
  T lo, hi;
};
namespace evolve_bounds {
inline constexpr OptionBounds<int> pop{2, 1000000};
inline constexpr OptionBounds<double> mut{0.0, 1.0};
inline constexpr OptionBounds<std::int64_t> generations{0, std::numeric_limits<std::int64_t>::max()};
inline constexpr OptionBounds<std::int64_t> evals{1, 1000000000000};
inline constexpr OptionBounds<int> cells{1, 100000};
inline constexpr OptionBounds<double> crossover_rate{0.0, 1.0};
inline constexpr OptionBounds<int> emitters{0, 1000000};
inline constexpr OptionBounds<std::uint64_t> seed{0, std::numeric_limits<std::uint64_t>::max()};
inline constexpr OptionBounds<int> threads{0, 4096};
inline constexpr OptionBounds<int> replace{0, std::numeric_limits<int>::max()};
inline constexpr OptionBounds<int> max_modules{1, 10000};
inline constexpr OptionBounds<double> frequency{0.0, 100.0};
inline constexpr OptionBounds<int> refine_evals{1, 100000000};
inline constexpr OptionBounds<int> refine_every{1, 100000000};
inline constexpr OptionBounds<int> refine_top{1, 1000000};
}  // namespace evolve_bounds

}  // namespace adam
