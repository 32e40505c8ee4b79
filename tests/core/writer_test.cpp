#include <gtest/gtest.h>

#include <random>

#include "test_util.hpp"

namespace adam {
namespace {

TEST(Writer, FollowsTheSeedsFormattingRules) {
  const ScriptSpec s = parse_script("STRUCTURE Ha P3(Hb P5(Hc)) Hd P7(P4 E He) PARAMETERS Ha.initAngle(30) Hd.soft(true,1,2)");
  EXPECT_EQ(write_script(s),
            "STRUCTURE\n"
            "  Ha\n"
            "    P3(Hb\n"
            "      P5(Hc))\n"
            "  Hd\n"
            "    P7(P4 E He)\n"
            "PARAMETERS\n"
            "  Ha.initAngle(30)\n"
            "  Hd.soft(true, 1, 2)\n");
}

TEST(Writer, RobotWriterOmitsDefaults) {
  const RobotSpec r = parse_robot(
      "STRUCTURE Ha P4 Hb PARAMETERS H.initAngle(0) Hb.powered(true, -60, 60, 100, 60, 0.2, 0) Ha.soft(false, 0, 0)");
  EXPECT_EQ(write_robot(r),
            "STRUCTURE\n"
            "  Ha P4 Hb\n"
            "PARAMETERS\n"
            "  Hb.powered(true, 60, 60, 100, 60, 0.2, 0)\n");
}

TEST(Writer, KeepsBodyPartsCommentsAndOrientation) {
  const char* text = R"(// a leg
leg {
  STRUCTURE
    // the thigh
    H_l H_f
  PARAMETERS
    H_l.initAngle(-60)
}

ORIENTATION(0, 0, 90)
STRUCTURE
  Ha
    P2(E leg)
PARAMETERS
  // the phase of the one leg
  H_l__leg1.powered(true, -60, 60, 100, 60, 0.2, 90)
  // end
)";
  const ScriptSpec s = parse_script(text);
  EXPECT_EQ(write_script(s), text);
}

// A comment between a structure's last ')' and PARAMETERS, or just before a part's '}', is
// written before PARAMETERS (or '}') and must be read back into the same place, so that
// `adam fmt` is a fixed point (a find of the roundtrip fuzzer).
TEST(Writer, CommentsBeforeParametersAndBracesStayPut) {
  const char* text =
      "a {\n  STRUCTURE\n    Ha0 P5(Ha1 P5(Ha2 ) // c\n  )\n  // d\n  PARAMETERS\n"
      "    Ha0.initAngle(10) // e\n  // f\n}\nSTRUCTURE\n  Hm0 a // g\n  // h\nPARAMETERS // i\n// j\n";
  const ScriptSpec s = parse_script(text);
  const std::string once = write_script(s);
  EXPECT_EQ(write_script(parse_script(once)), once);
  for (const char* c : {"// c", "// d", "// e", "// f", "// g", "// h", "// i", "// j"})
    EXPECT_NE(once.find(c), std::string::npos) << c << " lost:\n" << once;
  EXPECT_LT(once.find("// c"), once.find("  PARAMETERS"));
  EXPECT_LT(once.find("// f"), once.find("}"));
}

TEST(Writer, NumbersReadBackExactly) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-7, 149.99999999999997, 1e-300, 123456789.125})
    EXPECT_EQ(std::stod(format_number(v)), v) << format_number(v);
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(60), "60");
}

/// A random robot with random faces, orientations and parameters (faces kept free).
RobotSpec random_robot(std::mt19937& rng, int n) {
  std::vector<Module> ms;
  std::vector<std::uint16_t> used;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    Module m;
    m.name = "H" + std::to_string(i);
    if (i > 0) {
      for (int tries = 0;; ++tries) {
        const int p = static_cast<int>(rng() % i);
        const int f = static_cast<int>(rng() % 10);
        if (used[p] & (1u << f)) continue;
        m.parent = p;
        m.at = f;
        used[p] |= static_cast<std::uint16_t>(1u << f);
        break;
      }
      m.with = static_cast<int>(rng() % 10);
      m.orient = static_cast<Orientation>(rng() % 4);
    }
    used.push_back(i > 0 ? static_cast<std::uint16_t>(1u << m.with) : 0);
    HingeParams& p = m.params;
    p.init_angle_deg = std::round(u(rng) * 300 - 150);
    p.powered = rng() % 2;
    p.lo_stop_deg = u(rng) * 150;
    p.hi_stop_deg = u(rng) * 150;
    p.fmax = u(rng) * 1000;
    p.amplitude_deg = u(rng) * 180;
    p.frequency_hz = u(rng) * 5;
    p.phase_deg = (rng() % 12) * 30.0;
    p.soft = rng() % 3 == 0;
    p.spring = u(rng) * 100;
    p.damping = u(rng) * 10;
    ms.push_back(m);
  }
  return RobotSpec::from_modules(std::move(ms), {u(rng) * 90, 0, -u(rng) * 45});
}

TEST(Writer, ParseOfWriteIsTheIdentityOnRandomRobots) {
  std::mt19937 rng(7);
  for (int k = 0; k < 300; ++k) {
    const RobotSpec r = random_robot(rng, 1 + k % 40);
    ASSERT_NO_FATAL_FAILURE(test::expect_round_trip(r));
  }
}

TEST(Writer, DeepRobotsAreWrittenWithoutRecursion) {
  // A robot whose limbs nest 5000 deep: each module hangs at P5 of the previous one (what
  // a body part nested in limbs, or a long evolution, can make).
  std::vector<Module> ms(5000);
  for (int i = 0; i < 5000; ++i) {
    ms[i].name = "H" + std::to_string(i);
    ms[i].parent = i - 1;
    ms[i].at = 5;
  }
  const RobotSpec r = RobotSpec::from_modules(std::move(ms));
  const std::string text = write_robot(r);
  EXPECT_EQ(text.find("P5(H1"), text.find("P5("));
  // Indentation stops growing after 64 levels, so the text stays linear in the depth.
  EXPECT_LT(text.size(), 5000u * 150u);
  // It reads back as the same robot, and fmt is a fixed point on it.
  const RobotSpec back = parse_robot(text);
  ASSERT_EQ(back.size(), r.size());
  for (std::size_t i = 0; i < r.size(); ++i) ASSERT_EQ(back[i], r[i]) << "module " << i;
  EXPECT_EQ(back, r);
  EXPECT_EQ(write_script(parse_script(text)), text);
}

// One robot, one text (issue 14): `Ha P9(Hb)` is `Ha Hb`, and limbs are written by face,
// except where that would change the robot (part names, a part's chain tail).
std::string fmt(const std::string& text) { return write_script(parse_script(text)); }

TEST(Writer, OneTextPerRobot) {
  EXPECT_EQ(fmt("STRUCTURE Ha P9(Hb) PARAMETERS"), fmt("STRUCTURE Ha Hb PARAMETERS"));
  EXPECT_EQ(fmt("STRUCTURE Ha P9(P0 N Hb) PARAMETERS"), fmt("STRUCTURE Ha Hb PARAMETERS"));
  EXPECT_EQ(fmt("STRUCTURE Ha P9(Hb P9(Hc)) PARAMETERS"), fmt("STRUCTURE Ha Hb Hc PARAMETERS"));
  EXPECT_EQ(fmt("STRUCTURE Ha P7(Hc) P3(Hb) PARAMETERS"), fmt("STRUCTURE Ha P3(Hb) P7(Hc) PARAMETERS"));
  EXPECT_EQ(fmt("STRUCTURE Ha P9(Hd) P3(Hb) PARAMETERS"), fmt("STRUCTURE Ha P3(Hb) Hd PARAMETERS"));
  EXPECT_EQ(fmt("STRUCTURE Ha P5(Hx P9(Hy)) PARAMETERS"), fmt("STRUCTURE Ha P5(Hx Hy) PARAMETERS"));
  // A limb with one part use may move among limbs without part uses.
  const std::string leg = "leg { STRUCTURE Hl PARAMETERS } ";
  EXPECT_EQ(fmt(leg + "STRUCTURE Ha P7(leg) P3(Hb) PARAMETERS"), fmt(leg + "STRUCTURE Ha P3(Hb) P7(leg) PARAMETERS"));
}

TEST(Writer, CanonicalTextKeepsTheRobot) {
  const std::string leg = "leg { STRUCTURE Hl Hm PARAMETERS Hl.initAngle(10) } ";
  const std::string tail = "tail { STRUCTURE Ht P9(Hu) PARAMETERS } ";
  for (const std::string& text : {
           std::string("STRUCTURE Ha P9(Hb) P3(Hc) PARAMETERS Hb.initAngle(20)"),
           std::string("STRUCTURE Ha P7(Hc) P9(Hb P5(Hd)) P3(He) PARAMETERS"),
           // Two part uses keep their order, so H_l__leg1 stays the same leg.
           leg + "STRUCTURE Ha P7(leg) P3(leg) PARAMETERS Hl__leg1.initAngle(30)",
           leg + "STRUCTURE Ha P9(leg) P3(leg) PARAMETERS Hl__leg1.initAngle(30)",
           // A P9 limb on a part's head chain stays a limb: what follows a use hangs from the tail.
           tail + "STRUCTURE Ha tail P3(Hb) PARAMETERS",
           tail + "STRUCTURE Ha P6(tail P5(Hb)) PARAMETERS Hu__tail1.initAngle(-40)",
       }) {
    const ScriptSpec s = parse_script(text);
    const std::string once = write_script(s);
    EXPECT_EQ(parse_robot(once), expand(s)) << text << "\nwritten as\n" << once;
    EXPECT_EQ(write_script(parse_script(once)), once) << text;
  }
  EXPECT_NE(fmt(tail + "STRUCTURE Ha tail P3(Hb) PARAMETERS").find("P9(Hu)"), std::string::npos);
}

TEST(Writer, OverridesGiveTheScriptTheOtherRobotsParameters) {
  const ScriptSpec script = parse_script(
      "leg { STRUCTURE H_leg H_foot PARAMETERS H_leg.powered(true, -60, 60, 100, 60, 0.2, 0) }\n"
      "STRUCTURE Ha P6(leg) Hb P6(leg) PARAMETERS Ha.initAngle(10)");
  const RobotSpec before = expand(script);
  RobotSpec after = before;
  std::size_t leg2 = 0;
  while (after[leg2].name != "H_leg__leg2") ++leg2;
  after.params(leg2).phase_deg = 90;  // one motor's phase and one initial angle change
  after.params(0).init_angle_deg = -20;
  const ScriptSpec patched = script_with_overrides(script, before, after);
  EXPECT_EQ(expand(patched), after);
  // Two settings appended to the main section; the body part stays as written.
  ASSERT_EQ(patched.main.params.size(), script.main.params.size() + 2);
  EXPECT_EQ(write_script(patched).substr(0, write_script(script).find("STRUCTURE", 1)),
            write_script(script).substr(0, write_script(script).find("STRUCTURE", 1)));
  EXPECT_EQ(patched.main.params.back().target, "H_leg__leg2");
  EXPECT_EQ(patched.main.params.back().function, ParamCall::Function::Powered);
  EXPECT_EQ(write_script(script_with_overrides(script, before, before)), write_script(script));
  // Parameters no call sets are not carried over.
  RobotSpec soft = before;
  soft.params(1).soft = true;
  EXPECT_NE(expand(script_with_overrides(script, before, soft)), soft);
}

TEST(ScriptWarnings, PoweredAndSoftSaysPoweredWins) {
  const RobotSpec r = parse_robot(
      "STRUCTURE Ha Hb Hc PARAMETERS Hb.powered(true, 60, 60, 100, 30, 1, 0) Hb.soft(true, 10, 1) Hc.soft(true, 1, 1)",
      "w.adam");
  const auto w = robot_warnings(r);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].module, "Hb");
  EXPECT_EQ(w[0].str(),
            "w.adam:1:14: warning: module 'Hb' is both powered and soft: powered wins (the motor drives it; its "
            "spring and damping are ignored)");
  // From the defaults too: every module of the section.
  EXPECT_EQ(robot_warnings(parse_robot("STRUCTURE Ha Hb PARAMETERS H.powered(true, 60, 60, 100, 30, 1, 0) "
                                       "H.soft(true, 10, 1)"))
                .size(),
            2u);
  EXPECT_TRUE(robot_warnings(parse_robot("STRUCTURE Ha PARAMETERS Ha.powered(true, 60, 60, 100, 30, 1, 0) "
                                         "Ha.soft(false, 10, 1)"))
                  .empty());
}

}  // namespace
}  // namespace adam
