#include <gtest/gtest.h>

#include "test_util.hpp"

namespace adam {
namespace {

using test::error_of;

TEST(Expand, TheSeedsFiveSpellingsOfHaHbAreOneRobot) {
  const RobotSpec a = parse_robot("STRUCTURE Ha Hb PARAMETERS");
  for (const char* s : {"STRUCTURE Ha P9(Hb) PARAMETERS", "STRUCTURE Ha P0 Hb PARAMETERS",
                        "STRUCTURE Ha N Hb PARAMETERS", "STRUCTURE Ha P9(P0 N Hb) PARAMETERS"})
    EXPECT_EQ(parse_robot(s), a) << s;
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].parent, 0);
  EXPECT_EQ(a[1].at, 9);
  EXPECT_EQ(a[1].with, 0);
  EXPECT_EQ(a[1].orient, Orientation::N);
}

TEST(Expand, ChildrenAreInCanonicalFaceOrder) {
  // Text order P7 before P3; the tree keeps children by face, so both spellings are equal.
  EXPECT_EQ(parse_robot("STRUCTURE Ha P7(Hc) P3(Hb) Hd PARAMETERS"),
            parse_robot("STRUCTURE Ha P3(Hb) P7(Hc) Hd PARAMETERS"));
  const RobotSpec r = parse_robot("STRUCTURE Ha P7(Hc) P3(Hb) Hd PARAMETERS");
  EXPECT_EQ(r[1].name, "Hb");
  EXPECT_EQ(r[2].name, "Hc");
  EXPECT_EQ(r[3].name, "Hd");
  EXPECT_EQ(r.children(0), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(r.child_at(0, 7), 2);
  EXPECT_EQ(r.child_at(0, 5), -1);
}

TEST(Expand, BodyPartNamesGrowInsideOut) {
  const RobotSpec r = parse_robot(R"(
    toe { STRUCTURE H_t PARAMETERS }
    leg { STRUCTURE H_leg P5(toe) PARAMETERS }
    STRUCTURE H_body P1(leg) P3(leg) PARAMETERS)");
  ASSERT_EQ(r.size(), 5u);
  EXPECT_GE(r.find("H_leg__leg1"), 0);
  EXPECT_GE(r.find("H_leg__leg2"), 0);
  EXPECT_GE(r.find("H_t__toe1__leg1"), 0);
  EXPECT_GE(r.find("H_t__toe2__leg2"), 0);
  EXPECT_EQ(r[r.find("H_t__toe2__leg2")].parent, r.find("H_leg__leg2"));
  EXPECT_EQ(r[r.find("H_leg__leg2")].at, 3);
}

TEST(Expand, UsesAreCountedDepthFirstInTextOrder) {
  const RobotSpec r = parse_robot(R"(
    toe { STRUCTURE H_t PARAMETERS }
    leg { STRUCTURE H_leg P5(toe) PARAMETERS }
    STRUCTURE H_body P1(leg) P2(toe) P3(leg) PARAMETERS)");
  EXPECT_GE(r.find("H_t__toe1__leg1"), 0);
  EXPECT_EQ(r[r.find("H_t__toe2")].at, 2);
  EXPECT_GE(r.find("H_t__toe3__leg2"), 0);
}

TEST(Expand, PartUseTakesTheUseSitesAttachment) {
  const RobotSpec r = parse_robot("leg { STRUCTURE H_l H_f PARAMETERS } STRUCTURE Ha P2(P4 E leg) PARAMETERS");
  const int l = r.find("H_l__leg1");
  ASSERT_GE(l, 0);
  EXPECT_EQ(r[l].parent, 0);
  EXPECT_EQ(r[l].at, 2);
  EXPECT_EQ(r[l].with, 4);
  EXPECT_EQ(r[l].orient, Orientation::E);
  EXPECT_EQ(r[r.find("H_f__leg1")].parent, l);
}

TEST(Expand, WhatFollowsAPartHangsFromItsChainTail) {
  const RobotSpec r = parse_robot("seg { STRUCTURE H_a P5(H_x) H_b PARAMETERS } STRUCTURE seg seg P3(Hz) PARAMETERS");
  ASSERT_EQ(r.size(), 7u);
  EXPECT_EQ(r[0].name, "H_a__seg1");
  EXPECT_EQ(r[r.find("H_a__seg2")].parent, r.find("H_b__seg1"));
  EXPECT_EQ(r[r.find("Hz")].parent, r.find("H_b__seg2"));
}

TEST(Expand, ParameterPrecedence) {
  // built-in < main H. < part H. < part settings < main settings.
  const RobotSpec r = parse_robot(R"(
    leg {
      STRUCTURE H_l H_f
      PARAMETERS H.initAngle(20) H_f.initAngle(30) H.soft(true, 5, 1)
    }
    STRUCTURE Ha P5(leg) P3(leg) P1(Hb)
    PARAMETERS H.initAngle(10) H.powered(true, 60, 60, 100, 30, 1, 0)
               H_f__leg2.initAngle(40) Hb.initAngle(-5) Hb.initAngle(-6))");
  EXPECT_EQ(r[r.find("Ha")].params.init_angle_deg, 10);          // main H.
  EXPECT_EQ(r[r.find("Hb")].params.init_angle_deg, -6);          // main setting, later wins
  EXPECT_EQ(r[r.find("H_l__leg1")].params.init_angle_deg, 20);   // part H. over main H.
  EXPECT_EQ(r[r.find("H_f__leg1")].params.init_angle_deg, 30);   // part setting
  EXPECT_EQ(r[r.find("H_f__leg2")].params.init_angle_deg, 40);   // main setting of an expanded name
  EXPECT_TRUE(r[r.find("H_l__leg1")].params.powered);            // main H. reaches every module
  EXPECT_TRUE(r[r.find("H_l__leg1")].params.soft);
  EXPECT_FALSE(r[r.find("Ha")].params.soft);
  const HingeParams& p = r[r.find("Ha")].params;
  EXPECT_EQ(p.amplitude_deg, 30);
  EXPECT_EQ(p.frequency_hz, 1);
}

TEST(Expand, StopsMayBeWrittenWithEitherSign) {
  EXPECT_EQ(parse_robot("STRUCTURE Ha PARAMETERS Ha.powered(true, -60, 60, 100, 60, 0.2, 0)"),
            parse_robot("STRUCTURE Ha PARAMETERS Ha.powered(true, 60, 60, 100, 60, 0.2, 0)"));
  const RobotSpec r = parse_robot("STRUCTURE Ha PARAMETERS Ha.powered(true, -60, -30, 100, 60, 0.2, 0)");
  EXPECT_EQ(r[0].params.lo_stop_deg, 60);
  EXPECT_EQ(r[0].params.hi_stop_deg, 30);
}

TEST(Expand, HeadOrientation) {
  const RobotSpec r = parse_robot("ORIENTATION(10, 20, 30) STRUCTURE Ha PARAMETERS");
  EXPECT_EQ(r.head_orientation_deg(), (std::array<double, 3>{10, 20, 30}));
}

TEST(ExpandErrors, NamesFacesAndParts) {
  EXPECT_EQ(error_of("STRUCTURE Ha Hb\n  Ha PARAMETERS"), "2:3: duplicate identifier 'Ha' (first at t.adam:1:11)");
  EXPECT_EQ(error_of("STRUCTURE Ha P9(Hb) Hc PARAMETERS"), "1:21: face P9 of 'Ha' is already used");
  EXPECT_EQ(error_of("STRUCTURE Ha P5(Hb) P5(Hc) PARAMETERS"), "1:24: face P5 of 'Ha' is already used");
  EXPECT_EQ(error_of("STRUCTURE Ha Hb P0(Hc) PARAMETERS"), "1:20: face P0 of 'Hb' is already used");
  EXPECT_EQ(error_of("STRUCTURE Ha P4 Hb P4(Hc) PARAMETERS"), "1:23: face P4 of 'Hb' is already used");
  EXPECT_EQ(error_of("STRUCTURE Ha PARAMETERS Hb.initAngle(3)"), "1:25: unknown module 'Hb'");
  EXPECT_EQ(error_of("STRUCTURE Ha P5(leg) PARAMETERS"), "1:17: unknown body part 'leg'");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl P5(leg) PARAMETERS } STRUCTURE Ha PARAMETERS"), "1:23: body part 'leg' uses itself");
  EXPECT_EQ(error_of("arm { STRUCTURE Ha P5(leg) PARAMETERS } leg { STRUCTURE Hl PARAMETERS } STRUCTURE Hb PARAMETERS"),
            "1:23: body part 'leg' is used before it is declared");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl PARAMETERS } leg { STRUCTURE Hm PARAMETERS } STRUCTURE Ha PARAMETERS"),
            "1:33: duplicate body part 'leg' (first declared at t.adam:1:1)");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl PARAMETERS Hx.initAngle(1) } STRUCTURE Ha PARAMETERS"),
            "1:31: unknown module 'Hx' in body part 'leg'");
  // The part's head already carries its chain at P9: attaching another module there is a face used twice.
  EXPECT_EQ(error_of("leg { STRUCTURE Hl P9(Hm) PARAMETERS } STRUCTURE Ha leg Hb PARAMETERS"),
            "1:57: face P9 of module 'Hl__leg1' is already used");
  EXPECT_EQ(error_of("leg { STRUCTURE Hl P5(Hm) PARAMETERS } STRUCTURE Ha leg P5(Hx) PARAMETERS"),
            "1:60: face P5 of module 'Hl__leg1' is already used");
  EXPECT_EQ(error_of("leg { STRUCTURE H_a PARAMETERS } STRUCTURE H_a__leg1 leg PARAMETERS"),
            "1:17: module name 'H_a__leg1' of the expansion collides with the module at t.adam:1:44");
}

}  // namespace
}  // namespace adam
