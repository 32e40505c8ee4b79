#include <gtest/gtest.h>

#include <sstream>

#include "test_util.hpp"

namespace adam {
namespace {

using test::error_of;

TEST(Parser, MinimalScript) {
  const ScriptSpec s = parse_script("STRUCTURE Ha PARAMETERS");
  ASSERT_EQ(s.main.nodes.size(), 1u);
  EXPECT_EQ(s.main.nodes[0].name, "Ha");
  EXPECT_FALSE(s.main.nodes[0].is_part);
  EXPECT_TRUE(s.main.params.empty());
  EXPECT_FALSE(s.head_orientation_deg.has_value());
}

TEST(Parser, ChainLimbsPositionsOrientations) {
  const ScriptSpec s = parse_script("STRUCTURE Ha P3(Hb) Hd P7(P4 E Hc) P2 S He PARAMETERS");
  const auto& n = s.main.nodes;
  ASSERT_EQ(n.size(), 5u);
  EXPECT_EQ(n[1].name, "Hb");
  EXPECT_EQ(n[1].parent, 0);
  EXPECT_TRUE(n[1].is_limb);
  EXPECT_EQ(n[1].at, 3);
  EXPECT_EQ(n[2].name, "Hd");
  EXPECT_EQ(n[2].parent, 0);
  EXPECT_FALSE(n[2].is_limb);
  EXPECT_EQ(n[2].at, 9);
  EXPECT_EQ(n[3].name, "Hc");
  EXPECT_EQ(n[3].parent, 2);
  EXPECT_EQ(n[3].at, 7);
  EXPECT_EQ(n[3].with, 4);
  EXPECT_EQ(n[3].orient, Orientation::E);
  EXPECT_EQ(n[4].name, "He");
  EXPECT_EQ(n[4].parent, 2);  // the chain goes on from Hd, not from the limb
  EXPECT_EQ(n[4].with, 2);
  EXPECT_EQ(n[4].orient, Orientation::S);
}

TEST(Parser, LimbsNestAndHoldChains) {
  const ScriptSpec s = parse_script("STRUCTURE Ha P5(Hb Hc P1(W Hd)) PARAMETERS");
  const auto& n = s.main.nodes;
  ASSERT_EQ(n.size(), 4u);
  EXPECT_EQ(n[2].parent, 1);
  EXPECT_FALSE(n[2].is_limb);
  EXPECT_EQ(n[3].parent, 2);
  EXPECT_EQ(n[3].orient, Orientation::W);
}

TEST(Parser, BodyPartsAndOrientation) {
  const ScriptSpec s = parse_script(R"(
    leg { STRUCTURE H_leg H_foot PARAMETERS H_leg.initAngle(-60) }
    arm_2 { STRUCTURE H_a P5(leg) PARAMETERS }
    ORIENTATION(0, 90, -45.5)
    STRUCTURE H_body P2(E leg) P6(arm_2) PARAMETERS H.initAngle(10)
  )");
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[0].name, "leg");
  EXPECT_EQ(s.parts[0].params.size(), 1u);
  EXPECT_TRUE(s.parts[1].nodes[1].is_part);
  ASSERT_TRUE(s.head_orientation_deg.has_value());
  EXPECT_DOUBLE_EQ((*s.head_orientation_deg)[2], -45.5);
  EXPECT_TRUE(s.main.nodes[1].is_part);
  EXPECT_EQ(s.main.nodes[1].orient, Orientation::E);
  EXPECT_EQ(s.main.params[0].target, "H");
}

TEST(Parser, ParameterFunctionsAndBooleans) {
  const ScriptSpec s = parse_script(
      "STRUCTURE Ha PARAMETERS Ha.initAngle(30) Ha.powered(true, -60, 60, 100, 60, 0.2, 0) Ha.soft(false, 1e1, 0)");
  ASSERT_EQ(s.main.params.size(), 3u);
  EXPECT_EQ(s.main.params[0].function, ParamCall::Function::InitAngle);
  EXPECT_EQ(s.main.params[1].function, ParamCall::Function::Powered);
  EXPECT_EQ(s.main.params[1].args, (std::vector<double>{1, -60, 60, 100, 60, 0.2, 0}));
  EXPECT_EQ(s.main.params[2].args, (std::vector<double>{0, 10, 0}));
}

TEST(Parser, IdentifiersWithDigitsAndUnderscores) {
  const RobotSpec r = parse_robot("STRUCTURE H_body0 H3 Hx_y_9 PARAMETERS");
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.find("Hx_y_9"), 2);
}

TEST(Parser, WhitespaceAndCommentsAreFree) {
  EXPECT_EQ(parse_robot("STRUCTURE\tHa\n\n  Hb // tail\nPARAMETERS // nothing"),
            parse_robot("STRUCTURE Ha Hb PARAMETERS"));
}

// The seed's own example: a missing argument.
TEST(ParserErrors, MissingArgumentOfSoft) {
  EXPECT_EQ(error_of("STRUCTURE Ha\nPARAMETERS H.soft(true, 10, 1) Ha.soft(false)"), "2:45: expected ',' found ')'");
}

TEST(ParserErrors, ExactLocations) {
  EXPECT_EQ(error_of("Ha"), "1:1: expected STRUCTURE found 'Ha'");
  EXPECT_EQ(error_of("STRUCTURE PARAMETERS"), "1:11: expected a module or body part found 'PARAMETERS'");
  EXPECT_EQ(error_of("STRUCTURE Ha Hb"), "1:16: expected PARAMETERS found end of file");
  EXPECT_EQ(error_of("STRUCTURE Ha P5(Hb PARAMETERS"), "1:20: expected ')' found 'PARAMETERS'");
  EXPECT_EQ(error_of("STRUCTURE Ha P5() PARAMETERS"), "1:17: expected a module or body part found ')'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.fly(1)"), "1:28: unknown function 'fly': expected initAngle, powered, soft, cpg or neuron");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha initAngle(1)"), "1:28: expected '.' found 'initAngle'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(1, 2)"), "1:39: expected ')' found ',' (initAngle takes 1 arguments)");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.soft(1, 2, 3)"), "1:33: expected true or false found '1'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(true)"), "1:38: expected a number found 'true'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(nan)"), "1:38: expected a number found 'nan'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(inf)"), "1:38: expected a number found 'inf'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(1e400)"), "1:38: number '1e400' is out of the range of a double");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(.5)"), "1:38: numbers must not start with a point: write '0.5' instead of '.5'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS foo"), "1:25: expected a parameter setting (module.function(...)) or end of file found 'foo'");
  EXPECT_EQ(error_of("STRUCTURE H PARAMETERS"), "1:11: expected a module or body part found 'H'");
  EXPECT_EQ(error_of("STRUCTURE P4 Ha PARAMETERS"), "1:11: expected the head module, found the position 'P4' (the head is not attached to anything)");
  EXPECT_EQ(error_of("STRUCTURE Ha P4 PARAMETERS"), "1:17: expected a module or body part found 'PARAMETERS'");
  EXPECT_EQ(error_of("STRUCTURE Ha E PARAMETERS"), "1:16: expected a module or body part found 'PARAMETERS'");
  EXPECT_EQ(error_of("ORIENTATION(1, 2) STRUCTURE Ha PARAMETERS"), "1:17: expected ',' found ')'");
  EXPECT_EQ(error_of("leg STRUCTURE Ha PARAMETERS"), "1:1: expected STRUCTURE found 'leg'");
  EXPECT_EQ(error_of("leg { STRUCTURE Ha PARAMETERS"), "1:30: expected '}' found end of file");
  EXPECT_EQ(error_of("Hleg { STRUCTURE Ha PARAMETERS } STRUCTURE Hb PARAMETERS"),
            "1:1: body part names must not start with 'H' (reserved for hinge modules): found 'Hleg'");
  EXPECT_EQ(error_of("N { STRUCTURE Ha PARAMETERS } STRUCTURE Hb PARAMETERS"), "1:1: expected a body part name, found the keyword 'N'");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS\n  Ha.initAngle(1)\n  STRUCTURE"),
            "3:3: expected a parameter setting (module.function(...)) or end of file found 'STRUCTURE'");
}

TEST(ParserErrors, MissingParametersDoesNotHideTheStructuresError) {
  EXPECT_EQ(error_of("STRUCTURE H1 P6(leg)"), "1:17: unknown body part 'leg'");
  EXPECT_EQ(error_of("STRUCTURE Ha P3(Hb) P3(Hc)"), "1:24: face P3 of 'Ha' is already used");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl P2(foot) }\nSTRUCTURE Ha leg PARAMETERS"), "1:23: unknown body part 'foot'");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl }\nSTRUCTURE Ha leg PARAMETERS"), "1:20: expected PARAMETERS found '}'");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl PARAMETERS }\nSTRUCTURE Ha P6(leg)"), "2:21: expected PARAMETERS found end of file");
}

TEST(ParserErrors, ValuesOutOfTheSeedsRanges) {
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(150.5)"), "1:38: initial angle 150.5 is out of range [-150, 150]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(-151)"), "1:38: initial angle -151 is out of range [-150, 150]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.powered(true, 151, 60, 100, 60, 0.2, 0)"),
            "1:42: stop 151 is out of range: its magnitude must be in [0, 150]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.powered(true, 60, -160, 100, 60, 0.2, 0)"),
            "1:46: stop -160 is out of range: its magnitude must be in [0, 150]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.powered(true, 60, 60, -1, 60, 0.2, 0)"),
            "1:50: maximal force -1 is out of range [0, 10000]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.soft(true, -10, 0)"), "1:39: spring constant -10 is out of range [0, 100000]");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.initAngle(150)"), "no error");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Ha.powered(true, -150, 150, 0, 180, 100, -360)"), "no error");
}

TEST(Parser, DebugTraceShowsProgressUpToTheError) {
  std::ostringstream trace;
  ParseOptions options;
  options.trace = &trace;
  EXPECT_THROW(parse_script("STRUCTURE Ha PARAMETERS H.soft(true, 10, 1) Ha.soft(false)", "q.adam", options), ParseError);
  const std::string t = trace.str();
  EXPECT_NE(t.find("--> structure: STRUCTURE Ha"), std::string::npos) << t;
  EXPECT_NE(t.find("--> parameter H: H . soft ( true , 10 , 1 )"), std::string::npos) << t;
  EXPECT_NE(t.find("Ha . soft ( false --> q.adam:1:58: expected ',' found ')'"), std::string::npos) << t;
}

}  // namespace
}  // namespace adam
