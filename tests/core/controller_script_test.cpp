// The closed-loop part of the script (docs/script.md, docs/controllers.md): CONTROLLER(...),
// cpg(...) and neuron(...), their ranges and places in errors, and the writers' round trip.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "adam/script.hpp"
#include "test_util.hpp"

namespace adam {
namespace {

using test::error_of;

const char* kCpgWorm =
    "CONTROLLER(cpg)\n"
    "STRUCTURE Ha Hb\n"
    "PARAMETERS\n"
    "  H.powered(true, 60, 60, 100, 30, 1, 0)\n"
    "  Hb.cpg(2.5, -90, 0.5)\n";

TEST(ControllerScript, ParsesTheKindAndTheGenes) {
  const RobotSpec r = parse_robot(kCpgWorm);
  EXPECT_EQ(r.controller(), ControllerKind::Cpg);
  const HingeParams& b = r[1].params;
  EXPECT_EQ(b.cpg_coupling, 2.5);
  EXPECT_EQ(b.cpg_phase_bias_deg, -90);
  EXPECT_EQ(b.cpg_feedback, 0.5);
  EXPECT_EQ(r[0].params.cpg_coupling, 0.0);  // built-in default
  const RobotSpec n = parse_robot(
      "CONTROLLER(neural) STRUCTURE Ha PARAMETERS Ha.neuron(0.5, -1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, -1, -2, -3, -4)");
  EXPECT_EQ(n.controller(), ControllerKind::Neural);
  EXPECT_EQ(n[0].params.neuron_tau_s, 0.5);
  EXPECT_EQ(n[0].params.neuron_bias, -1);
  EXPECT_EQ(n[0].params.neuron_weights[0], 1);
  EXPECT_EQ(n[0].params.neuron_weights[13], -4);
}

TEST(ControllerScript, OldScriptsAreSineAndSayNothingNew) {
  const RobotSpec r = parse_robot("STRUCTURE Ha Hb PARAMETERS H.powered(true, 60, 60, 100, 30, 1, 0)");
  EXPECT_EQ(r.controller(), ControllerKind::Sine);
  EXPECT_EQ(write_robot(r).find("CONTROLLER"), std::string::npos);
  EXPECT_EQ(write_robot(r).find("cpg"), std::string::npos);
  // CONTROLLER(sine) is the same robot; the robot writer leaves the default out, fmt keeps it.
  EXPECT_EQ(parse_robot("CONTROLLER(sine) STRUCTURE Ha Hb PARAMETERS H.powered(true, 60, 60, 100, 30, 1, 0)"), r);
  EXPECT_EQ(write_script(parse_script("CONTROLLER(sine) STRUCTURE Ha PARAMETERS")),
            "CONTROLLER(sine)\nSTRUCTURE\n  Ha\nPARAMETERS\n");
}

TEST(ControllerScript, ErrorsNameThePlace) {
  EXPECT_EQ(error_of("CONTROLLER(fast) STRUCTURE Ha PARAMETERS"), "1:12: expected sine, cpg or neural found 'fast'");
  EXPECT_EQ(error_of("CONTROLLER cpg STRUCTURE Ha PARAMETERS"), "1:12: expected '(' found 'cpg'");
  EXPECT_EQ(error_of("CONTROLLER(cpg STRUCTURE Ha PARAMETERS"), "1:16: expected ')' found 'STRUCTURE'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.cpg(101, 0, 0)"), "1:32: coupling 101 is out of range [0, 100]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.cpg(1, 0)"), "1:36: expected ',' found ')'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.neuron(0.001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)"),
            "1:35: time constant 0.001 is out of range [0.01, 10]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.neuron(1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 11)"),
            "1:80: weight 11 is out of range [-10, 10]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.neuron(1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)"),
            "1:81: expected ')' found ',' (neuron takes 16 arguments)");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.ctrnn(1)"),
            "1:28: unknown function 'ctrnn': expected initAngle, powered, soft, cpg or neuron");
  // CONTROLLER is a keyword now: no body part may take its name.
  EXPECT_EQ(error_of("STRUCTURE Ha CONTROLLER PARAMETERS"), "1:14: expected PARAMETERS found 'CONTROLLER'");
}

TEST(ControllerScript, LayeringAndBodyPartsCarryTheGenes) {
  // H. defaults, a part's own settings and the main section's, later wins (docs/script.md).
  const RobotSpec r = parse_robot(
      "leg { STRUCTURE Hl PARAMETERS Hl.cpg(3, 45, 0) }\n"
      "CONTROLLER(cpg)\nSTRUCTURE Ha P1(leg) P3(leg)\nPARAMETERS\n  H.cpg(1, 0, 0)\n  Hl__leg2.cpg(5, -45, 1)\n");
  EXPECT_EQ(r[0].params.cpg_coupling, 1);
  EXPECT_EQ(r[r.find("Hl__leg1")].params.cpg_coupling, 3);
  EXPECT_EQ(r[r.find("Hl__leg2")].params.cpg_phase_bias_deg, -45);
}

TEST(ControllerScript, WritersRoundTripAndFmtIsAFixedPoint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 100; ++k) {
    RobotSpec r = parse_robot("STRUCTURE Ha Hb P3(Hc Hd) PARAMETERS H.powered(true, 60, 60, 100, 30, 1, 0)");
    r.set_controller(k % 3 == 0 ? ControllerKind::Sine : k % 3 == 1 ? ControllerKind::Cpg : ControllerKind::Neural);
    for (std::size_t i = 0; i < r.size(); ++i) {
      HingeParams& p = r.params(i);
      if (rng() % 2) {
        p.cpg_coupling = 50 + 50 * u(rng);
        p.cpg_phase_bias_deg = 360 * u(rng);
        p.cpg_feedback = 100 * u(rng);
      }
      if (rng() % 2) {
        p.neuron_tau_s = 0.01 + 4.995 * (1 + u(rng));
        p.neuron_bias = 10 * u(rng);
        for (double& w : p.neuron_weights) w = rng() % 3 ? 10 * u(rng) : 0.0;
      }
    }
    ASSERT_NO_FATAL_FAILURE(test::expect_round_trip(r));
  }
}

TEST(ControllerScript, FmtKeepsTheControllerAndItsComments) {
  const std::string text =
      "// a worm\n"
      "ORIENTATION(0, 0, 90)\n"
      "// closed loop\n"
      "CONTROLLER(neural)\n"
      "STRUCTURE\n"
      "  Ha\n"
      "PARAMETERS\n"
      "  Ha.neuron(0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0)\n";
  EXPECT_EQ(write_script(parse_script(text)), text);
}

}  // namespace
}  // namespace adam
