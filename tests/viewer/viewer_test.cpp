// adam_viewer without a browser: the page's assembly, its embedded data, argument checks,
// and the evolution report read from a run folder (tests/browser checks the pages render).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "adam/script.hpp"
#include "adam/viewer.hpp"

namespace adam {
namespace {

namespace fs = std::filesystem;

RobotSpec robot_of(const char* text) { return parse_robot(text, "test.adam"); }

/// The JSON data embedded in a page.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script id=\"adam-data\" type=\"application/json\">";
  const std::size_t a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

TEST(HingeKind, PoweredWinsOverSoft) {
  HingeParams p;
  EXPECT_EQ(hinge_kind(p), HingeKind::Rigid);
  p.soft = true;
  EXPECT_EQ(hinge_kind(p), HingeKind::Elastic);
  p.powered = true;
  EXPECT_EQ(hinge_kind(p), HingeKind::Powered);
  EXPECT_STREQ(hinge_kind_name(HingeKind::Elastic), "elastic");
}

TEST(ReplayPage, IsOneFileWithThreeJsAndTheRunsData) {
  const RobotSpec robot = robot_of(R"(STRUCTURE Ha Hb Hc PARAMETERS
      Hb.powered(true, 60, 60, 100, 40, 1, 0)  Hc.soft(true, 50, 1))");
  SimulationOptions opt = default_simulation_options();
  opt.time_s = 1.0;
  const Replay r = simulate_replay(robot, opt, {"title <&>", 0.5, "orbit"});
  ASSERT_TRUE(r.result.valid) << r.result.reason;
  const std::string html = replay_html(r);
  EXPECT_EQ(html.find("@ADAM_"), std::string::npos);         // every placeholder filled
  EXPECT_NE(html.find("Three.js Authors"), std::string::npos);  // three.js is embedded
  EXPECT_NE(html.find("<title>title &lt;&amp;&gt;</title>"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  const nlohmann::json d = page_data(html);
  EXPECT_EQ(d["page"], "replay");
  EXPECT_EQ(d["camera"], "orbit");
  ASSERT_EQ(d["modules"].size(), 3u);
  EXPECT_EQ(d["modules"][0]["kind"], "rigid");
  EXPECT_EQ(d["modules"][1]["kind"], "powered");
  EXPECT_EQ(d["modules"][2]["kind"], "elastic");
  EXPECT_EQ(d["cubes"].size(), 6u);
  EXPECT_EQ(d["times"].size(), r.trajectory.frames.size());
  EXPECT_GE(d["times"].size(), 30u);  // 1 s at 30 Hz
  EXPECT_EQ(d["poses"][0].size(), 7 * r.trajectory.body_cubes.size());
  EXPECT_DOUBLE_EQ(d["result"]["fitness"].get<double>(), std::round(r.result.fitness * 1e6) / 1e6);
}

TEST(ReplayPage, DataCannotCloseTheScriptElement) {
  const RobotSpec robot = robot_of("STRUCTURE Ha PARAMETERS");
  Replay r = simulate_replay(robot);
  r.result.reason = "</script><script>alert(1)</script>";
  const std::string html = replay_html(r);
  EXPECT_EQ(html.find("</script><script>alert"), std::string::npos);
  EXPECT_EQ(page_data(html)["result"]["reason"], r.result.reason);
}

TEST(ReplayPage, RejectsATrajectoryOfAnotherRobot) {
  const Replay two = simulate_replay(robot_of("STRUCTURE Ha Hb PARAMETERS"));
  Replay wrong = two;
  wrong.robot = robot_of("STRUCTURE Ha PARAMETERS");
  try {
    replay_html(wrong);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "replay: expected a trajectory of 2 cubes (2 per module), got 4");
  }
  Replay bad_camera = two;
  bad_camera.options.camera = "top";
  EXPECT_THROW(replay_html(bad_camera), std::invalid_argument);
}

TEST(ReplayPage, SelfIntersectingRobotIsShownAsPlaced) {
  // A chain folded back onto itself (adam check: 'Ha' and 'Hc' intersect).
  const RobotSpec robot = robot_of("STRUCTURE Ha Hb Hc Hd PARAMETERS Hb.initAngle(150) Hc.initAngle(150)");
  const Replay r = simulate_replay(robot);
  EXPECT_FALSE(r.result.valid);
  EXPECT_NE(r.result.reason.find("self-intersecting"), std::string::npos);
  ASSERT_EQ(r.trajectory.frames.size(), 1u);
  EXPECT_EQ(r.trajectory.body_cubes.size(), 8u);
  EXPECT_NO_THROW(replay_html(r));
}

TEST(EvolutionReport, ChartsComeFromTheLogColumns) {
  const fs::path dir = fs::temp_directory_path() / "adam_viewer_test_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "log.csv") << "generation,evaluations,best,mean,median,worst,invalid_intersection,invalid_too_large,"
                                    "invalid_simulation,diversity,mean_modules,evaluated,sim_wall_s,wall_s\n"
                                    "0,10,1.5,0.5,0.4,0,2,0,1,0.9,3,10,0.1,0.2\n"
                                    "1,14,2.5,1.0,0.8,0,0,1,0,0.8,3.5,4,0.05,0.4\n";
  std::ofstream(dir / "best.adam") << "STRUCTURE Ha Hb PARAMETERS Hb.powered(true, 60, 60, 100, 40, 1, 0)\n";
  std::vector<std::pair<std::string, std::string>> facts;
  const std::vector<Chart> charts = evolution_charts((dir / "log.csv").string(), &facts);
  ASSERT_EQ(charts.size(), 5u);
  EXPECT_EQ(charts[0].title, "fitness");
  ASSERT_EQ(charts[0].series.size(), 3u);
  EXPECT_EQ(charts[0].series[0].name, "best");
  EXPECT_EQ(charts[0].series[0].y, (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(charts[1].series[0].y, (std::vector<double>{2, 0}));
  EXPECT_EQ(charts[2].title, "evaluations per second");
  EXPECT_DOUBLE_EQ(charts[2].series[0].y[0], 50.0);  // 10 evaluations in 0.2 s
  EXPECT_DOUBLE_EQ(charts[2].series[0].y[1], 20.0);  // 4 more in 0.2 s
  EXPECT_EQ(facts.front(), (std::pair<std::string, std::string>{"generation", "1"}));

  EvolutionReportOptions ro;
  ro.simulation.time_s = 0.5;
  ro.refresh_s = 7;
  MorphologyPoint p = describe_morphology(robot_of("STRUCTURE Ha P5(Hb) Hc PARAMETERS"), 1.0, true);
  EXPECT_EQ(p.modules, 3);
  EXPECT_EQ(p.limbs, 1);
  EXPECT_GT(p.hull_volume_m3, 2.0);
  const std::string path = write_evolution_report(dir.string(), ro, {p});
  EXPECT_EQ(path, (dir / "report.html").string());
  std::ifstream in(path);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const nlohmann::json d = page_data(html);
  EXPECT_EQ(d["page"], "report");
  EXPECT_EQ(d["refresh_s"], 7);
  EXPECT_EQ(d["charts"].size(), 5u);
  EXPECT_EQ(d["replay"]["modules"].size(), 2u);
  EXPECT_EQ(d["population"]["points"].size(), 1u);
  fs::remove_all(dir);
}

TEST(ReportPage, ChartsCarryTheLogAxisAndTheBands) {
  ReportPage page;
  Chart anytime{"quad_phase: held-out score, fixed budget", "evaluations", "score", {1, 10, 100}, {}, false};
  anytime.x_log = true;
  anytime.series.push_back({"random", {0.5, 1.0, 1.5}, {0.25, NAN, 1.0}, {0.75, 1.25, 2.0}});
  anytime.series.push_back({"cmaes", {0.5, 2.0, 3.0}});
  page.charts = {anytime, Chart{"plain", "generation", "m", {0, 1}, {{"best", {1, 2}}}, true}};
  const nlohmann::json d = page_data(report_html(page));
  ASSERT_EQ(d["charts"].size(), 2u);
  const nlohmann::json& c = d["charts"][0];
  EXPECT_EQ(c["x_log"], true);
  EXPECT_EQ(c["series"][0]["lo"], nlohmann::json::parse("[0.25, null, 1.0]"));  // NaN: a gap
  EXPECT_EQ(c["series"][0]["hi"], nlohmann::json::parse("[0.75, 1.25, 2.0]"));
  EXPECT_FALSE(c["series"][1].contains("lo"));  // no band: no keys, as before bands existed
  EXPECT_FALSE(c["series"][1].contains("hi"));
  EXPECT_EQ(d["charts"][1]["x_log"], false);
  EXPECT_EQ(d["charts"][1]["y_from_zero"], true);
  EXPECT_FALSE(c.contains("y_range"));  // no fixed range: the data's
}

TEST(ReportPage, AFixedYRangeIsCarriedAndAnEmptyOneRefused) {
  Chart share{"ECDF", "evaluations", "share", {1, 10}, {{"random", {0.1, 0.4}}}, false};
  share.y_min = 0;
  share.y_max = 1;
  ReportPage page;
  page.charts = {share};
  EXPECT_EQ(page_data(report_html(page))["charts"][0]["y_range"], nlohmann::json::parse("[0.0, 1.0]"));
  page.charts[0].y_max = 0;
  EXPECT_THROW(report_html(page), std::invalid_argument);
}

TEST(ReportPage, RejectsABandOfAnotherLength) {
  ReportPage page;
  page.charts = {Chart{"anytime", "evaluations", "score", {1, 10, 100}, {{"random", {1, 2, 3}, {0, 1}, {2, 3, 4}}}}};
  try {
    report_html(page);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "chart 'anytime', series 'random': expected a band (lo, hi) of 3 values each, got 2 and 3");
  }
  page.charts[0].series[0].lo = {0, 1, 2};
  EXPECT_NO_THROW(report_html(page));
  page.charts[0].series[0].hi.clear();  // lo without hi is no band either
  EXPECT_THROW(report_html(page), std::invalid_argument);
  page.charts[0].series[0] = {"random", {1, 2}};
  EXPECT_THROW(report_html(page), std::invalid_argument);  // y's own length check
}

TEST(EvolutionReport, MissingLogIsAnError) {
  EXPECT_THROW(evolution_charts("/nonexistent/log.csv"), std::runtime_error);
}

}  // namespace
}  // namespace adam
