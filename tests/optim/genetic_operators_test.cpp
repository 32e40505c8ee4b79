#include "adam/genetic_operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "adam/script.hpp"
#include "adam/tree_ga.hpp"
#include "adam/validation.hpp"

namespace adam {
namespace {

/// Every invariant the GA relies on: canonical preorder, consistent look-up table and
/// subtree sizes, unique names, one module per face, parameters in range, script round trip.
void expect_consistent(const RobotSpec& r) {
  ASSERT_FALSE(r.empty());
  RobotSpec rebuilt = RobotSpec::from_modules(r.modules(), r.head_orientation_deg());
  rebuilt.set_controller(r.controller());
  EXPECT_EQ(rebuilt, r) << write_robot(r);
  std::set<std::string> names;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Module& m = r[i];
    names.insert(m.name);
    EXPECT_EQ(r.find(m.name), static_cast<int>(i));
    int size = 1;
    std::set<int> faces;
    for (int c : r.children(static_cast<int>(i))) {
      size += r[static_cast<std::size_t>(c)].subtree_size;
      EXPECT_TRUE(faces.insert(r[static_cast<std::size_t>(c)].at).second);
      if (i > 0) {
        EXPECT_NE(r[static_cast<std::size_t>(c)].at, m.with);
      }
    }
    EXPECT_EQ(m.subtree_size, size);
    EXPECT_EQ(check_params(m.params), "") << m.name;
  }
  EXPECT_EQ(names.size(), r.size());
  EXPECT_EQ(parse_robot(write_robot(r)), r);
}

TEST(RandomRobot, FollowsTheSeedsInitialisationRules) {
  OperatorOptions o;
  Rng rng(1);
  std::uint64_t counter = 0;
  int rigid = 0, powered = 0, elastic = 0, with_default = 0, attached = 0;
  for (int k = 0; k < 300; ++k) {
    const RobotSpec r = random_robot(rng, o, counter);
    expect_consistent(r);
    EXPECT_LE(r.tree_depth(), 3);
    for (std::size_t i = 0; i < r.size(); ++i) {
      int limbs = 0;
      for (int c : r.children(static_cast<int>(i))) limbs += r[static_cast<std::size_t>(c)].at != kDefaultAtFace;
      EXPECT_LE(limbs, 2);
      const HingeParams& p = r[i].params;
      if (p.powered) {
        ++powered;
        EXPECT_EQ(p.frequency_hz, o.init.frequency_hz);
        EXPECT_EQ(std::fmod(p.phase_deg, 30.0), 0.0);
      } else if (p.soft) {
        ++elastic;
      } else {
        ++rigid;
      }
      if (i > 0) {
        ++attached;
        with_default += r[i].with == kDefaultWithFace;
      }
    }
  }
  EXPECT_GT(rigid, 2 * elastic);
  EXPECT_GT(powered, 2 * elastic);
  EXPECT_GT(with_default, attached / 2);  // default positions are more likely
}

TEST(RandomRobot, NeverExceedsTheModuleLimit) {
  OperatorOptions o;
  o.max_modules = 3;
  o.init.p_chain = 1.0;
  o.init.p_limb = 1.0;  // uncapped: 1 + 3 + 9 + 27 modules
  Rng rng(2);
  std::uint64_t counter = 0;
  for (int k = 0; k < 50; ++k) EXPECT_EQ(random_robot(rng, o, counter).size(), 3u);
}

TEST(Mutation, KeepsTreesValidAndTheLookUpTableConsistent) {
  OperatorOptions o;
  o.mutation_rate = 0.1;
  o.max_modules = 20;
  Rng rng(3);
  std::uint64_t counter = 0;
  int changed = 0;
  for (int k = 0; k < 200; ++k) {
    RobotSpec r = random_robot(rng, o, counter);
    for (int m = 0; m < 5; ++m) {
      changed += mutate(r, rng, o, counter);
      expect_consistent(r);
      EXPECT_LE(static_cast<int>(r.size()), o.max_modules);
    }
  }
  EXPECT_GT(changed, 500);
}

TEST(Mutation, RateZeroChangesNothing) {
  OperatorOptions o;
  o.mutation_rate = 0.0;
  Rng rng(4);
  std::uint64_t counter = 0;
  RobotSpec r = random_robot(rng, o, counter);
  const RobotSpec before = r;
  EXPECT_FALSE(mutate(r, rng, o, counter));
  EXPECT_EQ(r, before);
}

TEST(Mutation, FreeFacesGrowAndOccupiedFacesLoseTheirLimb) {
  // Rate 1: every face of the head mutates. P9 carries Hb (deleted with its subtree); the
  // nine free faces each grow a new module.
  RobotSpec r = parse_robot("STRUCTURE Ha Hb Hc PARAMETERS");
  OperatorOptions o;
  o.mutation_rate = 1.0;
  o.max_modules = 100;
  Rng rng(5);
  std::uint64_t counter = 0;
  ASSERT_TRUE(mutate(r, rng, o, counter));
  expect_consistent(r);
  EXPECT_EQ(r[0].name, "Ha");
  EXPECT_EQ(r.find("Hb"), -1);
  EXPECT_EQ(r.find("Hc"), -1);
  ASSERT_EQ(r.size(), 10u);
  for (Face f = 0; f < 9; ++f) EXPECT_GE(r.child_at(0, f), 0) << f;
  EXPECT_EQ(r.child_at(0, 9), -1);
}

TEST(Mutation, BooleansFlipAndNumbersFollowTheFlag) {
  OperatorOptions o;
  o.mask = GeneMask::parameters_only("powered");
  o.mutation_rate = 1.0;
  Rng rng(6);
  std::uint64_t counter = 0;
  RobotSpec r = parse_robot("STRUCTURE Ha PARAMETERS");
  ASSERT_TRUE(mutate(r, rng, o, counter));
  EXPECT_TRUE(r[0].params.powered);
  EXPECT_EQ(r[0].params.frequency_hz, o.init.frequency_hz);  // drawn as at initialisation
  ASSERT_TRUE(mutate(r, rng, o, counter));
  EXPECT_EQ(r[0].params, HingeParams{});  // unpowered again: the built-in defaults
}

TEST(Mutation, FrozenStructureChangesOnlyTheNamedParameters) {
  const RobotSpec base = parse_robot(R"(STRUCTURE Ha Hb P1(Hc) Hd PARAMETERS
    Ha.powered(true, 60, 60, 100, 30, 1, 0)
    Hb.powered(true, 60, 60, 100, 30, 1, 90)
    Hc.soft(true, 10, 1)
    Hd.initAngle(20))");
  OperatorOptions o;
  o.mask = GeneMask::parameters_only("phase,amplitude");
  o.mutation_rate = 0.5;
  Rng rng(7);
  std::uint64_t counter = 0;
  int changed = 0;
  for (int k = 0; k < 100; ++k) {
    RobotSpec r = base;
    changed += mutate(r, rng, o, counter);
    ASSERT_TRUE(same_structure(r, base));
    for (std::size_t i = 0; i < r.size(); ++i) {
      EXPECT_EQ(r[i].name, base[i].name);
      HingeParams p = r[i].params;
      p.phase_deg = base[i].params.phase_deg;
      p.amplitude_deg = base[i].params.amplitude_deg;
      EXPECT_EQ(p, base[i].params);
      if (!base[i].params.powered) {
        EXPECT_EQ(r[i].params, base[i].params);  // unpowered: nothing acts
      }
    }
  }
  EXPECT_GT(changed, 50);
}

TEST(Crossover, SwapsOneSubtreeAndKeepsNamesUnique) {
  OperatorOptions o;
  Rng rng(8);
  std::uint64_t counter = 0;
  for (int k = 0; k < 300; ++k) {
    const RobotSpec mother = random_robot(rng, o, counter);
    RobotSpec father = random_robot(rng, o, counter);
    if (k % 2) father = mother;  // identical names: every father module clashes
    const RobotSpec child = crossover(mother, father, rng, o, counter);
    expect_consistent(child);
    // Some subtree i of the mother was replaced by some subtree j of the father.
    bool explained = false;
    for (std::size_t i = 0; i < mother.size() && !explained; ++i)
      for (std::size_t j = 0; j < father.size() && !explained; ++j)
        explained = child.size() == mother.size() - mother[i].subtree_size + father[j].subtree_size;
    EXPECT_TRUE(explained);
    // Every module's parameters come from one of the parents.
    for (const Module& m : child.modules()) {
      bool found = false;
      for (const Module& x : mother.modules()) found |= x.params == m.params;
      for (const Module& x : father.modules()) found |= x.params == m.params;
      EXPECT_TRUE(found);
    }
  }
}

TEST(Crossover, ChoosesTheMothersSubtreeUniformly) {
  // The father is one distinctive module: the child is the mother with subtree i replaced
  // by it, and i = 0 (the head, p = 1/n) gives the father alone.
  const RobotSpec mother = parse_robot("STRUCTURE Ha Hb Hc Hd PARAMETERS");
  const RobotSpec father = parse_robot("STRUCTURE Hx PARAMETERS Hx.initAngle(10)");
  OperatorOptions o;
  Rng rng(9);
  std::uint64_t counter = 0;
  int sizes[5] = {0, 0, 0, 0, 0};
  const int draws = 8000;
  for (int k = 0; k < draws; ++k) ++sizes[crossover(mother, father, rng, o, counter).size()];
  // Replacing Ha, Hb, Hc, Hd gives 1, 2, 3, 4 modules, each with probability 1/4.
  for (int s = 1; s <= 4; ++s) EXPECT_NEAR(sizes[s] / double(draws), 0.25, 0.02) << s;
}

TEST(Crossover, FrozenStructureSwapsParametersOfOneSubtree) {
  const RobotSpec mother = parse_robot(R"(STRUCTURE Ha Hb Hc PARAMETERS
    H.powered(true, 60, 60, 100, 30, 1, 0))");
  const RobotSpec father = parse_robot(R"(STRUCTURE Ha Hb Hc PARAMETERS
    H.powered(true, 60, 60, 100, 45, 1, 90))");
  OperatorOptions o;
  o.mask = GeneMask::parameters_only("phase");
  Rng rng(10);
  std::uint64_t counter = 0;
  for (int k = 0; k < 50; ++k) {
    const RobotSpec child = crossover(mother, father, rng, o, counter);
    ASSERT_TRUE(same_structure(child, mother));
    bool from_father = false;
    for (std::size_t i = 0; i < child.size(); ++i) {
      EXPECT_EQ(child[i].params.amplitude_deg, 30.0);  // not evolved: the mother's
      if (child[i].params.phase_deg == 90.0) from_father = true;
      else EXPECT_FALSE(from_father) << "a swapped subtree is a suffix of this chain";
    }
    EXPECT_TRUE(from_father);
  }
  EXPECT_THROW(crossover(mother, parse_robot("STRUCTURE Ha PARAMETERS"), rng, o, counter), std::invalid_argument);
}

TEST(GeneMask, ParsesListsAndRefusesUnknownNames) {
  const GeneMask m = GeneMask::parameters_only("phase, amplitude");
  EXPECT_FALSE(m.structure);
  EXPECT_TRUE(m.phase);
  EXPECT_TRUE(m.amplitude);
  EXPECT_FALSE(m.fmax);
  EXPECT_EQ(m.to_string(), "amplitude,phase");
  EXPECT_EQ(GeneMask::parameters_only(m.to_string()), m);
  EXPECT_EQ(GeneMask{}.to_string(), "all");
  try {
    GeneMask::parameters_only("phase,colour");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'colour'"), std::string::npos);
  }
}

}  // namespace
}  // namespace adam

namespace adam {
namespace {

TEST(GeneRanges, SetFromTheCommandLineWithinTheScriptsLimits) {
  GeneRanges r;
  set_gene_range(r, "fmax=0:200");
  EXPECT_EQ(r.fmax.lo, 0.0);
  EXPECT_EQ(r.fmax.hi, 200.0);
  set_gene_range(r, "phase=-90:90.5");
  EXPECT_EQ(r.phase_deg.lo, -90.0);
  EXPECT_EQ(r.phase_deg.hi, 90.5);
  for (const char* bad : {"fmax", "fmax=1", "fmax=2:1", "fmax=0:10001", "wobble=0:1", "stop=-1:10", "fmax=a:2",
                          "fmax=0:nan", "frequency=0:1e400"})
    EXPECT_THROW(set_gene_range(r, bad), std::invalid_argument) << bad;
  // Robots drawn with a narrowed range stay in it.
  OperatorOptions o;
  set_gene_range(o.ranges, "fmax=10:20");
  set_gene_range(o.ranges, "frequency=2:2");
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const HingeParams p = random_hinge(rng, o);
    if (!p.powered) continue;
    EXPECT_GE(p.fmax, 10.0);
    EXPECT_LE(p.fmax, 20.0);
  }
}

TEST(GeneRanges, TheGaRefusesRangesOutsideTheScript) {
  GaSettings s;
  EXPECT_EQ(s.check(), "");
  s.operators.ranges.fmax = {0, 20000};
  EXPECT_NE(s.check().find("range fmax"), std::string::npos) << s.check();
  s.operators.ranges.fmax = {5, 1};
  EXPECT_NE(s.check().find("lo <= hi"), std::string::npos) << s.check();
}

}  // namespace
}  // namespace adam

namespace adam {
namespace {

TEST(ValidRandomRobots, AreValidDeterministicAndAsMany) {
  const std::vector<RobotSpec> a = valid_random_robots(12, 4), b = valid_random_robots(12, 4);
  ASSERT_EQ(a.size(), 12u);
  EXPECT_EQ(a, b);
  EXPECT_NE(valid_random_robots(12, 5), a);
  for (const RobotSpec& r : a) EXPECT_TRUE(validate(r).valid);
}

}  // namespace
}  // namespace adam

// Closed-loop genes (docs/controllers.md, docs/evolution.md): drawn, mutated and crossed over
// only in robots whose controller reads them, and every operator keeps the controller.
namespace adam {
namespace {

const HingeParams kDefaults{};

bool has_controller_genes(const HingeParams& p) {
  return p.cpg_coupling != kDefaults.cpg_coupling || p.cpg_phase_bias_deg != kDefaults.cpg_phase_bias_deg ||
         p.cpg_feedback != kDefaults.cpg_feedback || p.neuron_tau_s != kDefaults.neuron_tau_s ||
         p.neuron_bias != kDefaults.neuron_bias || p.neuron_weights != kDefaults.neuron_weights;
}

TEST(ControllerGenes, RandomRobotsOfAControllerDrawItsGenesInTheirRanges) {
  OperatorOptions o;
  o.init.controller = ControllerKind::Neural;
  Rng rng(21);
  std::uint64_t counter = 0;
  int powered = 0;
  for (int k = 0; k < 50; ++k) {
    const RobotSpec r = random_robot(rng, o, counter);
    EXPECT_EQ(r.controller(), ControllerKind::Neural);
    expect_consistent(r);
    for (const Module& m : r.modules()) {
      if (!m.params.powered) {
        EXPECT_FALSE(has_controller_genes(m.params));
        continue;
      }
      ++powered;
      EXPECT_GE(m.params.neuron_tau_s, o.ranges.tau_s.lo);
      EXPECT_LE(m.params.neuron_tau_s, o.ranges.tau_s.hi);
      for (double w : m.params.neuron_weights) {
        EXPECT_GE(w, o.ranges.weight.lo);
        EXPECT_LE(w, o.ranges.weight.hi);
      }
      EXPECT_EQ(m.params.cpg_coupling, 0.0);  // the CPG's genes are not the neural robot's
    }
  }
  EXPECT_GT(powered, 20);
}

TEST(ControllerGenes, SineRobotsDrawAsBefore) {
  // The sine reads no genes, so its random robots and mutants are those of before: no gene
  // is drawn (the random streams are the same), none is set.
  OperatorOptions o;
  Rng a(22);
  std::uint64_t ca = 0;
  for (int k = 0; k < 30; ++k) {
    RobotSpec r = random_robot(a, o, ca);
    EXPECT_EQ(r.controller(), ControllerKind::Sine);
    for (const Module& m : r.modules()) EXPECT_FALSE(has_controller_genes(m.params));
    o.mutation_rate = 0.3;
    mutate(r, a, o, ca);
    for (const Module& m : r.modules()) EXPECT_FALSE(has_controller_genes(m.params));
    o.mutation_rate = 0.01;
  }
  // A controller's genes are drawn from the same stream after the hinge's own numbers: the
  // first random CPG robot has the first sine robot's modules, faces and hinge kinds.
  OperatorOptions c;
  c.init.controller = ControllerKind::Cpg;
  Rng s(25), t(25);
  std::uint64_t cs = 0, ct = 0;
  const RobotSpec sine = random_robot(s, OperatorOptions{}, cs), cpg = random_robot(t, c, ct);
  EXPECT_EQ(cpg.controller(), ControllerKind::Cpg);
  ASSERT_GE(sine.size(), 1u);
  EXPECT_EQ(sine[0].params.powered, cpg[0].params.powered);
}

TEST(ControllerGenes, MutationChangesTheGenesOfTheRobotsControllerOnly) {
  const RobotSpec cpg = parse_robot(R"(CONTROLLER(cpg) STRUCTURE Ha Hb Hc PARAMETERS
    H.powered(true, 60, 60, 100, 30, 1, 0))");
  OperatorOptions o;
  o.mask = GeneMask::parameters_only("coupling,phase_bias,feedback,weights");
  o.mutation_rate = 1.0;
  Rng rng(23);
  std::uint64_t counter = 0;
  RobotSpec r = cpg;
  ASSERT_TRUE(mutate(r, rng, o, counter));
  EXPECT_EQ(r.controller(), ControllerKind::Cpg);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const HingeParams& p = r[i].params;
    EXPECT_NE(p.cpg_coupling, 0.0);
    EXPECT_NE(p.cpg_phase_bias_deg, 0.0);
    EXPECT_NE(p.cpg_feedback, 0.0);
    EXPECT_EQ(p.neuron_weights, kDefaults.neuron_weights);  // a CPG robot's weights act on nothing
    HingeParams rest = p;
    rest.cpg_coupling = rest.cpg_phase_bias_deg = rest.cpg_feedback = 0;
    EXPECT_EQ(rest, cpg[i].params);
  }
  // The same mask on a neural robot changes the weights and leaves the CPG's genes.
  RobotSpec n = cpg;
  n.set_controller(ControllerKind::Neural);
  ASSERT_TRUE(mutate(n, rng, o, counter));
  for (std::size_t i = 0; i < n.size(); ++i) {
    EXPECT_NE(n[i].params.neuron_weights, kDefaults.neuron_weights);
    EXPECT_EQ(n[i].params.cpg_coupling, 0.0);
  }
}

TEST(ControllerGenes, EveryOperatorKeepsTheController) {
  OperatorOptions o;
  o.init.controller = ControllerKind::Cpg;
  o.mutation_rate = 0.2;
  Rng rng(24);
  std::uint64_t counter = 0;
  for (int k = 0; k < 100; ++k) {
    RobotSpec mother = random_robot(rng, o, counter);
    RobotSpec father = random_robot(rng, o, counter);
    father.set_controller(ControllerKind::Neural);
    const RobotSpec child = crossover(mother, father, rng, o, counter);
    EXPECT_EQ(child.controller(), ControllerKind::Cpg);  // the mother's
    // A father's subtree brings its modules' genes along.
    for (const Module& m : child.modules()) {
      bool found = false;
      for (const Module& x : mother.modules()) found |= x.params == m.params;
      for (const Module& x : father.modules()) found |= x.params == m.params;
      EXPECT_TRUE(found);
    }
    mutate(mother, rng, o, counter);
    EXPECT_EQ(mother.controller(), ControllerKind::Cpg);
    expect_consistent(mother);
  }
  const RobotSpec neural = parse_robot(R"(CONTROLLER(neural) STRUCTURE Ha Hb PARAMETERS
    H.powered(true, 60, 60, 100, 30, 1, 0))");
  OperatorOptions frozen;
  frozen.mask = GeneMask::parameters_only("weights");
  const RobotSpec r = randomize_parameters(neural, rng, frozen);
  EXPECT_EQ(r.controller(), ControllerKind::Neural);
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_NE(r[i].params.neuron_weights, kDefaults.neuron_weights);
    HingeParams rest = r[i].params;
    rest.neuron_weights = kDefaults.neuron_weights;
    EXPECT_EQ(rest, neural[i].params);  // nothing else is drawn
  }
}

TEST(ControllerGenes, MaskNamesAndRanges) {
  const GeneMask m = GeneMask::parameters_only("weights,tau,coupling");
  EXPECT_TRUE(m.weights && m.tau && m.coupling);
  EXPECT_FALSE(m.bias || m.feedback || m.phase || m.phase_bias);
  EXPECT_EQ(GeneMask::parameters_only(m.to_string()), m);
  GeneRanges r;
  set_gene_range(r, "weight=-5:5");
  EXPECT_EQ(r.weight.lo, -5.0);
  EXPECT_THROW(set_gene_range(r, "weight=-20:5"), std::invalid_argument);  // outside the script's [-10, 10]
  set_gene_range(r, "tau=0.05:0.5");
  EXPECT_EQ(r.tau_s.hi, 0.5);
}

}  // namespace
}  // namespace adam
