// The one table of a hinge's evolved and tuned numbers (issue 30, item 4).
//
// Before this table the same genes were listed twice, by the GA (GeneRanges and its
// gene_range_table(): --range NAME=LO:HI) and by the NLopt refinement (its own bounds per
// TunedParam: --params, the memetic step), and the help texts listed a part of each. Every
// one of those now reads kGenes: a row per gene with its names, unit, the script's limits,
// the GA's default interval and the refinement's search bounds. Where the GA's interval and
// the refinement's bounds differ, both are kept as they were measured (every result stays
// bit-identical); the row says why they differ.
#pragma once

#include <string>

namespace adam {

/// A closed interval [lo, hi] numbers are drawn from (uniformly, hi itself has probability 0).
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// A continuous hinge parameter that refinement can tune.
/// The closed-loop genes (docs/controllers.md): Coupling and PhaseBias of a CPG edge (tuned
/// only on hinges with a powered ancestor), Feedback, and a neuron's Tau, Bias and Weight k.
enum class TunedParam {
  Phase, Amplitude, Frequency, InitAngle, LoStop, HiStop, Fmax, Coupling, PhaseBias, Feedback, Tau, Bias, Weight
};

/// Phases are periodic: [-180, 180) covers every value once (the refinement wraps them).
constexpr bool periodic(TunedParam p) { return p == TunedParam::Phase || p == TunedParam::PhaseBias; }

struct GeneRanges;

/// One gene: one number of a hinge (the 14 neuron weights share one row).
struct GeneInfo {
  const char* name;       ///< the CLI's snake case (--range, --params, messages)
  const char* alias;      ///< the script's camel case where it differs, accepted too; nullptr if none. The
                          ///< refinement's name of the parameter (trace columns) is alias, else name
  const char* unit;       ///< "" for dimensionless numbers
  Interval script;        ///< the script's own limits (docs/script.md); both intervals below lie inside
  /// The GA: --range name (lo_stop and hi_stop share "stop"), the GeneRanges field, its default.
  const char* range_name;
  Interval GeneRanges::*ga_field;
  Interval ga;
  /// The refinement: whether --params can name it, which parameter, its search bounds.
  bool tunable;
  TunedParam param;
  Interval refine;
};

/// The GA's default interval of the gene whose range_name is `range_name` (defined below the table).
constexpr Interval ga_default(const char* range_name);

/// Intervals of the evolved numbers, in script units; the defaults are kGenes' `ga` column.
/// The script's ranges (docs/script.md) where they make physical sense for 1 m, 1 kg cubes,
/// narrower where the script's range is far outside what a hinge of that size does
/// (docs/evolution.md).
struct GeneRanges {
  Interval init_angle_deg = ga_default("init_angle");
  Interval stop_deg = ga_default("stop");  ///< low and high stop
  Interval fmax = ga_default("fmax");      ///< N·m
  Interval amplitude_deg = ga_default("amplitude");
  Interval frequency_hz = ga_default("frequency");
  Interval phase_deg = ga_default("phase");
  Interval spring = ga_default("spring");    ///< N·m/rad
  Interval damping = ga_default("damping");  ///< N·m·s/rad
  // Closed-loop genes (docs/controllers.md), drawn and mutated only in robots whose
  // controller reads them: the CPG's three, the neuron's tau, bias and weights.
  Interval coupling = ga_default("coupling");  ///< 1/s
  Interval phase_bias_deg = ga_default("phase_bias");
  Interval feedback = ga_default("feedback");  ///< rad/s
  Interval tau_s = ga_default("tau");
  Interval bias = ga_default("bias");
  Interval weight = ga_default("weight");  ///< each of the 14
};

// clang-format off
/// The genes, in the GA's order (--range's help and GaSettings::check() read it in this order).
/// The numbers are those the GA and the refinement used before the table; a difference between
/// the `ga` and `refine` columns is explained on its row.
inline constexpr GeneInfo kGenes[] = {
    // name          alias        unit          script limits    --range name  GeneRanges field               GA interval     tunable  TunedParam               refine bounds
    {"init_angle",   "initAngle", "degrees",    {-150, 150},     "init_angle", &GeneRanges::init_angle_deg,   {-150, 150},    true,    TunedParam::InitAngle,   {-150, 150}},
    // One GA interval for both stops; the refinement bounds each.
    {"lo_stop",      "loStop",    "degrees",    {0, 150},        "stop",       &GeneRanges::stop_deg,         {0, 150},       true,    TunedParam::LoStop,      {0, 150}},
    {"hi_stop",      "hiStop",    "degrees",    {0, 150},        "stop",       &GeneRanges::stop_deg,         {0, 150},       true,    TunedParam::HiStop,      {0, 150}},
    // GA: up to the servo's stall torque (was [0, 500] before the servo limits of
    // docs/simulation.md); the refinement still searches the script's whole range. Differ
    // since the servo limits narrowed the GA's draws only; unify only with a measured rerun.
    {"fmax",         nullptr,     "N·m",        {0, 10000},      "fmax",       &GeneRanges::fmax,             {0, 200},       true,    TunedParam::Fmax,        {0, 10000}},
    {"amplitude",    nullptr,     "degrees",    {0, 180},        "amplitude",  &GeneRanges::amplitude_deg,    {0, 180},       true,    TunedParam::Amplitude,   {0, 180}},
    // GA: at dt = 0.01 s higher frequencies alias (docs/evolution.md); refinement: faster
    // oscillations of cube-sized modules only shake them (docs/refinement.md). Differ since the
    // two bounds were chosen separately; unify only with a measured rerun.
    {"frequency",    nullptr,     "Hz",         {0, 100},        "frequency",  &GeneRanges::frequency_hz,     {0.1, 3},       true,    TunedParam::Frequency,   {0, 5}},
    // The same circle once: the GA draws [0, 360); the refinement wraps phases into
    // [-180, 180) (periodic), and one reference phase stays fixed.
    {"phase",        nullptr,     "degrees",    {-360, 360},     "phase",      &GeneRanges::phase_deg,        {0, 360},       true,    TunedParam::Phase,       {-180, 180}},
    // Spring and damping act only on elastic hinges, which the refinement (powered hinges) never tunes.
    {"spring",       nullptr,     "N·m/rad",    {0, 100000},     "spring",     &GeneRanges::spring,           {0, 1000},      false,   TunedParam::Phase,       {0, 0}},
    {"damping",      nullptr,     "N·m·s/rad",  {0, 100000},     "damping",    &GeneRanges::damping,          {0, 100},       false,   TunedParam::Phase,       {0, 0}},
    // Closed-loop genes (docs/controllers.md): a coupling of 10/s locks within a tenth of a second.
    {"coupling",     nullptr,     "1/s",        {0, 100},        "coupling",   &GeneRanges::coupling,         {0, 10},        true,    TunedParam::Coupling,    {0, 10}},
    {"phase_bias",   nullptr,     "degrees",    {-360, 360},     "phase_bias", &GeneRanges::phase_bias_deg,   {-180, 180},    true,    TunedParam::PhaseBias,   {-180, 180}},
    {"feedback",     nullptr,     "rad/s",      {-100, 100},     "feedback",   &GeneRanges::feedback,         {-10, 10},      true,    TunedParam::Feedback,    {-10, 10}},
    // tau, bias, weight: the refinement searches a wider box than the GA draws from (a weight
    // of 5 on an input of scale 1 already saturates tanh, docs/refinement.md); no measurement
    // of either choice is recorded. Differ since the neuron genes came; unify only with a
    // measured rerun.
    {"tau",          nullptr,     "s",          {0.01, 10},      "tau",        &GeneRanges::tau_s,            {0.02, 1},      true,    TunedParam::Tau,         {0.02, 2}},
    {"bias",         nullptr,     "",           {-10, 10},       "bias",       &GeneRanges::bias,             {-2, 2},        true,    TunedParam::Bias,        {-3, 3}},
    // Each of the 14 (--evolve and --params say "weights": for --params the group of bias and
    // the 14, kGeneGroups).
    {"weight",       nullptr,     "",           {-10, 10},       "weight",     &GeneRanges::weight,           {-3, 3},        true,    TunedParam::Weight,      {-5, 5}},
};
// clang-format on

/// Names --params accepts for several genes at once.
struct GeneGroup {
  const char* name;
  const char* members[2];  ///< names of kGenes rows, in the order the parameters are tuned
};
inline constexpr GeneGroup kGeneGroups[] = {
    {"couplings", {"coupling", "phase_bias"}},
    {"weights", {"bias", "weight"}},
};

namespace detail {
constexpr bool same_name(const char* a, const char* b) {
  if (!a || !b) return a == b;
  for (; *a && *a == *b; ++a, ++b) {}
  return *a == *b;
}
}  // namespace detail

constexpr Interval ga_default(const char* range_name) {
  for (const GeneInfo& g : kGenes)
    if (detail::same_name(g.range_name, range_name)) return g.ga;
  throw "ga_default: no gene with this range name";  // a compile error where constant-evaluated
}

/// The defaults, constant-evaluated so that a misspelt range name above does not compile.
inline constexpr GeneRanges kDefaultGeneRanges{};

/// True when `text` is the gene's name or its alias.
constexpr bool names_gene(const GeneInfo& g, const char* text) {
  return detail::same_name(g.name, text) || (g.alias && detail::same_name(g.alias, text));
}

/// The tunable row of `p`. Throws std::invalid_argument for a parameter without one.
const GeneInfo& gene_of(TunedParam p);

/// "NAME=LO:HI UNIT" per GA range of `ranges` (lo_stop and hi_stop once, as "stop"), each on
/// its own indented line, with the script's limits: the help of adam evolve --range.
std::string gene_ranges_help(const GeneRanges& ranges);
/// The names --params accepts, comma-separated, and their aliases and groups: the help of
/// adam evolve --refine-params and the error of parse_tuned_params().
std::string tuned_param_names();
/// Every tunable gene with its search bounds and unit, each on its own indented line, then
/// the groups and aliases: the help of adam optimize --params.
std::string tuned_params_help();

}  // namespace adam
