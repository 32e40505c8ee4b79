// The one gene table (optim/include/adam/genes.hpp, issue 30 item 4): the GA's intervals and
// the refinement's bounds read from it are the numbers of before the table (written out
// here), every interval lies inside the script's limits, every name is accepted where it
// applies, and the help texts generated from it name every entry.
#include "adam/genes.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "adam/genetic_operators.hpp"
#include "adam/refine.hpp"
#include "adam/script.hpp"

namespace adam {
namespace {

void expect_interval(const Interval& got, double lo, double hi, const std::string& what) {
  EXPECT_EQ(got.lo, lo) << what;
  EXPECT_EQ(got.hi, hi) << what;
}

TEST(Genes, EveryIntervalLiesInsideTheScriptsLimits) {
  for (const GeneInfo& g : kGenes) {
    EXPECT_LE(g.script.lo, g.script.hi) << g.name;
    if (g.range_name) {
      EXPECT_LE(g.script.lo, g.ga.lo) << g.name;
      EXPECT_LT(g.ga.lo, g.ga.hi) << g.name;
      EXPECT_LE(g.ga.hi, g.script.hi) << g.name;
    }
    if (g.tunable) {
      EXPECT_LE(g.script.lo, g.refine.lo) << g.name;
      EXPECT_LT(g.refine.lo, g.refine.hi) << g.name;
      EXPECT_LE(g.refine.hi, g.script.hi) << g.name;
    }
  }
}

TEST(Genes, TheGasIntervalsAreThoseOfBeforeTheTable) {
  const GeneRanges r;
  expect_interval(r.init_angle_deg, -150, 150, "init_angle");
  expect_interval(r.stop_deg, 0, 150, "stop");
  expect_interval(r.fmax, 0, 200, "fmax");
  expect_interval(r.amplitude_deg, 0, 180, "amplitude");
  expect_interval(r.frequency_hz, 0.1, 3, "frequency");
  expect_interval(r.phase_deg, 0, 360, "phase");
  expect_interval(r.spring, 0, 1000, "spring");
  expect_interval(r.damping, 0, 100, "damping");
  expect_interval(r.coupling, 0, 10, "coupling");
  expect_interval(r.phase_bias_deg, -180, 180, "phase_bias");
  expect_interval(r.feedback, -10, 10, "feedback");
  expect_interval(r.tau_s, 0.02, 1, "tau");
  expect_interval(r.bias, -2, 2, "bias");
  expect_interval(r.weight, -3, 3, "weight");
  expect_interval(kDefaultGeneRanges.frequency_hz, 0.1, 3, "constant-evaluated frequency");

  // gene_range_table(): names, fields and the script's limits as the table of before listed them.
  struct Old {
    const char* name;
    Interval GeneRanges::*field;
    double script_lo, script_hi;
    const char* unit;
  };
  const std::vector<Old> old = {
      {"init_angle", &GeneRanges::init_angle_deg, -150, 150, "degrees"},
      {"stop", &GeneRanges::stop_deg, 0, 150, "degrees"},
      {"fmax", &GeneRanges::fmax, 0, 10000, "N·m"},
      {"amplitude", &GeneRanges::amplitude_deg, 0, 180, "degrees"},
      {"frequency", &GeneRanges::frequency_hz, 0, 100, "Hz"},
      {"phase", &GeneRanges::phase_deg, -360, 360, "degrees"},
      {"spring", &GeneRanges::spring, 0, 100000, "N·m/rad"},
      {"damping", &GeneRanges::damping, 0, 100000, "N·m·s/rad"},
      {"coupling", &GeneRanges::coupling, 0, 100, "1/s"},
      {"phase_bias", &GeneRanges::phase_bias_deg, -360, 360, "degrees"},
      {"feedback", &GeneRanges::feedback, -100, 100, "rad/s"},
      {"tau", &GeneRanges::tau_s, 0.01, 10, "s"},
      {"bias", &GeneRanges::bias, -10, 10, ""},
      {"weight", &GeneRanges::weight, -10, 10, ""},
  };
  const std::vector<GeneRangeInfo>& t = gene_range_table();
  ASSERT_EQ(t.size(), old.size());
  for (std::size_t i = 0; i < old.size(); ++i) {
    EXPECT_EQ(std::string(t[i].name), old[i].name);
    EXPECT_TRUE(t[i].field == old[i].field) << old[i].name;
    EXPECT_EQ(t[i].script_lo, old[i].script_lo) << old[i].name;
    EXPECT_EQ(t[i].script_hi, old[i].script_hi) << old[i].name;
    EXPECT_EQ(std::string(t[i].unit), old[i].unit) << old[i].name;
  }
}

TEST(Genes, TheRefinementsBoundsAreThoseOfBeforeTheTable) {
  struct Old {
    TunedParam param;
    const char* name;  // tuned_param_name(), the trace's column
    double lower, upper;
  };
  const std::vector<Old> old = {
      {TunedParam::Phase, "phase", -180, 180},       {TunedParam::Amplitude, "amplitude", 0, 180},
      {TunedParam::Frequency, "frequency", 0, 5},    {TunedParam::InitAngle, "initAngle", -150, 150},
      {TunedParam::LoStop, "loStop", 0, 150},        {TunedParam::HiStop, "hiStop", 0, 150},
      {TunedParam::Fmax, "fmax", 0, 10000},          {TunedParam::Coupling, "coupling", 0, 10},
      {TunedParam::PhaseBias, "phase_bias", -180, 180}, {TunedParam::Feedback, "feedback", -10, 10},
      {TunedParam::Tau, "tau", 0.02, 2},             {TunedParam::Bias, "bias", -3, 3},
      // Its name was "weights" before the table; the trace names weights MODULE.wK.
      {TunedParam::Weight, "weight", -5, 5},
  };
  int tunable = 0;
  for (const GeneInfo& g : kGenes) tunable += g.tunable;
  EXPECT_EQ(tunable, static_cast<int>(old.size()));
  for (const Old& o : old) {
    expect_interval(gene_of(o.param).refine, o.lower, o.upper, o.name);
    EXPECT_EQ(std::string(tuned_param_name(o.param)), o.name);
  }
  // The bounds a ParameterMap gives its slots are the table's.
  const RobotSpec robot =
      parse_robot("CONTROLLER(neural) STRUCTURE Ha Hb Hc PARAMETERS H.powered(true, 60, 60, 100, 30, 1, 0)");
  const ParameterMap map(robot, parse_tuned_params("phase,frequency,fmax,couplings,tau,weights"));
  for (const ParamSlot& s : map.slots()) {
    EXPECT_EQ(s.lower, gene_of(s.param).refine.lo) << tuned_param_name(s.param);
    EXPECT_EQ(s.upper, gene_of(s.param).refine.hi) << tuned_param_name(s.param);
  }
}

TEST(Genes, EveryNameIsAcceptedWhereItApplies) {
  for (const GeneInfo& g : kGenes) {
    if (g.range_name) {
      GeneRanges r;
      const std::string assignment =
          std::string(g.range_name) + "=" + format_number(g.ga.lo) + ":" + format_number(g.ga.hi);
      EXPECT_NO_THROW(set_gene_range(r, assignment)) << assignment;
      expect_interval(r.*(g.ga_field), g.ga.lo, g.ga.hi, assignment);
    }
    if (g.tunable) {
      EXPECT_EQ(parse_tuned_params(g.name), std::vector<TunedParam>{g.param}) << g.name;
      if (g.alias) {
        EXPECT_EQ(parse_tuned_params(g.alias), std::vector<TunedParam>{g.param}) << g.alias;
      }
    } else {
      EXPECT_THROW(parse_tuned_params(g.name), std::invalid_argument) << g.name;
    }
  }
  // The spellings of before the table.
  EXPECT_EQ(parse_tuned_params("init_angle,initAngle,lo_stop,loStop,hi_stop,hiStop"),
            (std::vector<TunedParam>{TunedParam::InitAngle, TunedParam::LoStop, TunedParam::HiStop}));
  EXPECT_EQ(parse_tuned_params("couplings"), (std::vector<TunedParam>{TunedParam::Coupling, TunedParam::PhaseBias}));
  EXPECT_EQ(parse_tuned_params("weights"), (std::vector<TunedParam>{TunedParam::Bias, TunedParam::Weight}));
  EXPECT_EQ(parse_tuned_params("phase,weights,tau"),
            (std::vector<TunedParam>{TunedParam::Phase, TunedParam::Bias, TunedParam::Weight, TunedParam::Tau}));
  // The message of an unknown name lists every tunable name and group.
  try {
    parse_tuned_params("phase,wings");
    ADD_FAILURE() << "wings accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'wings'"), std::string::npos) << what;
    for (const GeneInfo& g : kGenes)
      if (g.tunable) {
        EXPECT_NE(what.find(g.name), std::string::npos) << what;
      }
    for (const GeneGroup& group : kGeneGroups) EXPECT_NE(what.find(group.name), std::string::npos) << what;
  }
}

TEST(Genes, TheHelpTextsNameEveryEntryWithItsInterval) {
  const std::string ranges = gene_ranges_help(GeneRanges{});
  for (const GeneRangeInfo& g : gene_range_table()) {
    const Interval& r = kDefaultGeneRanges.*(g.field);
    const std::string entry = std::string("\n  ") + g.name + "=" + format_number(r.lo) + ":" + format_number(r.hi);
    EXPECT_NE(ranges.find(entry), std::string::npos) << entry << " in" << ranges;
  }
  EXPECT_NE(ranges.find("\n  fmax=0:200 N·m (script 0:10000)"), std::string::npos) << ranges;
  // A changed range shows in the help (adam evolve lists the ranges it would use).
  GeneRanges narrowed;
  set_gene_range(narrowed, "fmax=10:20");
  EXPECT_NE(gene_ranges_help(narrowed).find("\n  fmax=10:20 N·m"), std::string::npos);

  const std::string params = tuned_params_help();
  for (const GeneInfo& g : kGenes) {
    if (!g.tunable) continue;
    const std::string entry = std::string("\n  ") + g.name + " [" + format_number(g.refine.lo) + ", " +
                              format_number(g.refine.hi);
    EXPECT_NE(params.find(entry), std::string::npos) << entry << " in" << params;
    if (g.alias) {
      EXPECT_NE(params.find(g.alias), std::string::npos) << g.alias;
    }
  }
  for (const GeneGroup& group : kGeneGroups)
    EXPECT_NE(params.find(std::string("\n  ") + group.name + " = "), std::string::npos) << group.name;
  EXPECT_NE(params.find("\n  frequency [0, 5] Hz"), std::string::npos) << params;
  for (const GeneInfo& g : kGenes) {
    if (g.tunable) {
      EXPECT_NE(tuned_param_names().find(g.name), std::string::npos) << g.name;
    }
  }
}

}  // namespace
}  // namespace adam
