// The report's pure parts: the knee point and the selection on hand-computed fronts, the
// lower-limb muscles of the paper's body, the packed sand frames, and the page of a tiny run read
// back with libxml2 (a strict XML parser: the page is well-formed XML as well as HTML).
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xpath.h>
#include <libxml/xpathInternals.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/config.hpp"
#include "master/report/animation.hpp"
#include "master/report/page.hpp"
#include "master/report/selection.hpp"
#include "master/report/svg_chart.hpp"

namespace longjump::report {
namespace {

TEST(KneePoint, IsTheMemberFarthestFromTheLineBetweenTheExtremes) {
  // Minimised (f_a, f_b). Extremes (0, 10) and (10, 0): normalised, u = f_a / 10, v = f_b / 10,
  // the line u + v = 1. (2, 3): 1 - 0.5 = 0.5 from it (over sqrt 2); (4, 4): 0.2; (7, 2.5): 0.05.
  const std::vector<std::vector<double>> front = {{4, 4}, {0, 10}, {2, 3}, {10, 0}, {7, 2.5}};
  EXPECT_EQ(knee_point(front, 0, 1), std::optional<std::size_t>(2));
  // The same front with the objectives swapped has the same knee.
  std::vector<std::vector<double>> swapped;
  for (const auto& p : front) swapped.push_back({p[1], p[0]});
  EXPECT_EQ(knee_point(swapped, 0, 1), std::optional<std::size_t>(2));
}

TEST(KneePoint, DoesNotDependOnTheObjectivesUnits) {
  // The first test's front with f_a in thousandths and f_b in thousands: the same knee.
  const std::vector<std::vector<double>> front = {
      {0.004, 4000}, {0.0, 10000}, {0.002, 3000}, {0.010, 0}, {0.007, 2500}};
  EXPECT_EQ(knee_point(front, 0, 1), std::optional<std::size_t>(2));
  // Not the member nearest the ideal point: (2, 3.5) is nearer (0, 0) (4.03 against 4.50), but
  // (4.5, 0.2), at u + v = 0.47 against 0.55, is farther from the line u + v = 1.
  EXPECT_EQ(knee_point({{0, 10}, {10, 0}, {2, 3.5}, {4.5, 0.2}}, 0, 1),
            std::optional<std::size_t>(3));
}

TEST(KneePoint, NoneOnAConcaveOrTooSmallFront) {
  EXPECT_FALSE(knee_point({{0, 10}, {10, 0}, {6, 6}}, 0, 1));  // beyond the line
  EXPECT_FALSE(knee_point({{0, 10}, {10, 0}, {5, 5}}, 0, 1));  // on it
  EXPECT_FALSE(knee_point({{0, 10}, {10, 0}}, 0, 1));
}

RunConfig longjump_config(std::vector<v1::Objective> objectives) {
  RunConfig layer = load_preset(objectives.size() == 3 ? "paper-case2" : "paper-case1");
  layer.clear_objectives();
  for (const auto o : objectives) layer.add_objectives(o);
  return make_effective(layer);
}

TEST(Selection, LongestJumpLeastEffortKneeAndLowestJointLoad) {
  const RunConfig config = longjump_config({v1::DISTANCE, v1::EFFORT, v1::JOINT_LOAD});
  const ProblemInfo info = problem_info(config);
  // (distance m, effort, joint load N). Minimised J1 is -distance: the extremes are members 0
  // (-6, 5) and 1 (-5, 1); member 2 at u = 0.2, v = 0.25 is the knee; member 3 (u = 0.8,
  // v = 0.625) lies beyond the line; member 3 has the lowest load.
  const std::vector<std::vector<double>> front = {
      {6.0, 5.0, 3000}, {5.0, 1.0, 2500}, {5.8, 2.0, 2800}, {5.2, 3.5, 1200}};
  const auto chosen = select_solutions(config, info, front);
  ASSERT_EQ(chosen.size(), 4u);
  EXPECT_EQ(chosen[0].names, std::vector<std::string>{"longest-jump"});
  EXPECT_EQ(chosen[0].member, 0u);
  EXPECT_EQ(chosen[1].names, std::vector<std::string>{"least-effort"});
  EXPECT_EQ(chosen[1].member, 1u);
  EXPECT_EQ(chosen[2].names, std::vector<std::string>{"knee"});
  EXPECT_EQ(chosen[2].member, 2u);
  EXPECT_EQ(chosen[3].names, std::vector<std::string>{"lowest-joint-load"});
  EXPECT_EQ(chosen[3].member, 3u);
}

TEST(Selection, AMemberChosenTwiceIsOneSolutionWithBothNames) {
  const RunConfig config = longjump_config({v1::DISTANCE, v1::EFFORT});
  const auto chosen = select_solutions(config, problem_info(config), {{5.0, 2.0}, {6.0, 1.0}});
  ASSERT_EQ(chosen.size(), 1u);
  EXPECT_EQ(chosen[0].member, 1u);
  EXPECT_EQ(chosen[0].names, (std::vector<std::string>{"longest-jump", "least-effort"}));
}

TEST(LowerLimbMuscles, AreThoseOfThePaperBodyThatCrossTheHipOrBelow) {
  EXPECT_EQ(lower_limb_muscles(longjump_config({v1::DISTANCE, v1::EFFORT})),
            (std::vector<std::string>{"IL", "RF", "VAS", "TA", "EXTDG", "GLM", "HAM", "BFsh", "GAS",
                                      "SO", "FLXDG"}));
}

TEST(NiceTicks, AreRoundNumbersCoveringTheRange) {
  const auto ticks = nice_ticks(0.03, 0.97, 5);
  ASSERT_EQ(ticks.size(), 4u);
  EXPECT_DOUBLE_EQ(ticks[0], 0.2);
  EXPECT_DOUBLE_EQ(ticks[3], 0.8);
  EXPECT_EQ(nice_ticks(-2500, 7000, 5), (std::vector<double>{-2000, 0, 2000, 4000, 6000}));
}

// A solution's files as simulate would write them, small: two sand frames of three disks.
SolutionFiles tiny_solution(const RunConfig& config) {
  SolutionFiles f;
  f.status = "OK";
  f.objectives = {6.0, 5.0};
  f.touched_down = true;
  f.first_contact_time_s = 0.72;
  f.first_contact_x_m = 6.05;
  f.landing_mark_x_m = 6.0;
  f.landing_sequence_svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><g class=\"figure\">"
      "<line x1=\"0\" y1=\"0\" x2=\"5\" y2=\"5\"/></g></svg>\n";
  f.motion.labels = {"time"};
  for (const auto& s : config.body().segments())
    for (const char* c : {"_x", "_y", "_angle"}) f.motion.labels.push_back(s.name() + c);
  for (const double t : {0.7, 0.72, 0.74}) {
    std::vector<double> row = {t};
    for (int s = 0; s < config.body().segments_size(); ++s) row.insert(row.end(), {6.0, 0.5, -90});
    f.motion.rows.push_back(row);
  }
  f.activations.labels = {"time"};
  for (const auto& m : config.body().muscles()) f.activations.labels.push_back(m.name());
  f.joint_forces.labels = {"time", "hip_axial", "knee_axial", "ankle_axial"};
  for (const double t : {0.7, 0.72, 0.74}) {
    f.activations.rows.emplace_back(f.activations.labels.size(), 0.5);
    f.activations.rows.back()[0] = t;
    f.joint_forces.rows.push_back({t, 100, 200, 300});
  }
  f.frames.push_back(
      {0.7, {5.5, 6.0, 6.5}, {-0.01, -0.02, -0.29}, {0.01, 0.0105, 0.012}, {0, 1.5, 3.5}});
  f.frames.push_back(
      {0.72, {5.5, 6.0, 6.5}, {-0.01, -0.025, -0.29}, {0.01, 0.0105, 0.012}, {0.2, 2.0, 0}});
  return f;
}

TEST(Animation, PacksEveryDiskToAMillimetreAndTheSpeedToA255th) {
  const RunConfig config = longjump_config({v1::DISTANCE, v1::EFFORT});
  const SolutionFiles f = tiny_solution(config);
  const std::string text = animation_json(config, f);
  EXPECT_EQ(text.find_first_of("<>&"), std::string::npos);
  const auto j = nlohmann::json::parse(text);
  ASSERT_EQ(j["sand"].size(), 2u);
  // 0.3 s of approach before the first frame, every 20 ms, then one frame per sand frame.
  EXPECT_EQ(j["frames"].size(), 15u + 2u);
  EXPECT_EQ(j["segments"].size(), static_cast<std::size_t>(config.body().segments_size()));
  const SandFrame back = decode_sand(j["sand"][0].get<std::string>(), j["x0"].get<double>(),
                                     j["speedScale"].get<double>());
  ASSERT_EQ(back.x_m.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(back.x_m[i], f.frames[0].x_m[i], 0.0005);
    EXPECT_NEAR(back.y_m[i], f.frames[0].y_m[i], 0.0005);  // negative: below the surface
    EXPECT_NEAR(back.radius_m[i], f.frames[0].radius_m[i], 0.00005);
  }
  EXPECT_NEAR(back.speed_mps[1], 1.5, 3.0 / 255);
  EXPECT_DOUBLE_EQ(back.speed_mps[2], 3.0);  // faster than the scale: its last colour
}

// Without sand (sand.mode RFT or NONE) the body alone, every 20 ms from 0.3 s before its first
// contact (0.72 s) to the motion's end (0.74 s), and the end itself.
TEST(Animation, WithoutSandTheBodyAloneCoversTheWholeLanding) {
  const RunConfig config = longjump_config({v1::DISTANCE, v1::EFFORT});
  SolutionFiles f = tiny_solution(config);
  f.frames.clear();
  const auto j = nlohmann::json::parse(animation_json(config, f));
  EXPECT_TRUE(j["sand"].empty());
  ASSERT_EQ(j["frames"].size(), 16u + 1u);  // 0.42, 0.44, ..., 0.72, then 0.74
  EXPECT_NEAR(j["frames"].front()["t"].get<double>(), 0.42, 1e-9);
  EXPECT_NEAR(j["frames"].back()["t"].get<double>(), 0.74, 1e-9);
  for (const auto& frame : j["frames"]) EXPECT_EQ(frame["sand"].get<int>(), -1);
}

const xmlChar* xml(const char* text) {
  return reinterpret_cast<const xmlChar*>(text);
}

struct XmlDoc {
  std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)> doc{nullptr, xmlFreeDoc};
  // The number of nodes the XPath expression selects (XHTML and SVG namespaces as h: and s:).
  int count(const std::string& xpath) const {
    std::unique_ptr<xmlXPathContext, decltype(&xmlXPathFreeContext)> ctx(
        xmlXPathNewContext(doc.get()), xmlXPathFreeContext);
    xmlXPathRegisterNs(ctx.get(), xml("h"), xml("http://www.w3.org/1999/xhtml"));
    xmlXPathRegisterNs(ctx.get(), xml("s"), xml("http://www.w3.org/2000/svg"));
    std::unique_ptr<xmlXPathObject, decltype(&xmlXPathFreeObject)> result(
        xmlXPathEvalExpression(xml(xpath.c_str()), ctx.get()), xmlXPathFreeObject);
    if (!result || !result->nodesetval) return 0;
    return result->nodesetval->nodeNr;
  }
};

TEST(ReportPage, OfATinyRunIsWellFormedXmlWithEveryFigure) {
  RunRecord run;
  run.dir = "/tmp/run";
  run.config = longjump_config({v1::DISTANCE, v1::EFFORT});
  run.info = problem_info(run.config);
  run.config_hash = config_hash(run.config);
  run.archive = {{1, {6.0, 5.0}, 0.2, "aa"},
                 {2, {5.0, 1.0}, 0.3, "bb"},
                 {3, {5.8, 2.0}, 0.4, "cc"},
                 {4, {4.0, 6.0}, 2.5, "dd"}};  // 4 is dominated
  for (unsigned g = 1; g <= 3; ++g) {
    v1::HistoryRow h;
    h.set_generation(g);
    h.set_hypervolume(10.0 * g);
    h.set_archive_size(4);
    h.set_backups(7 * g);
    run.history.push_back(h);
  }
  run.failure_count = 2;
  run.failures_by_class = {{"the knee at # deg is # deg past its range", 2}};
  PageInput input;
  input.run = &run;
  SolutionReport sol;
  sol.selection = {{"longest-jump"}, {"longest jump"}, 0};
  sol.row = run.archive[0];
  sol.files = tiny_solution(run.config);
  sol.animation_json = animation_json(run.config, *sol.files);
  sol.outcome = "Re-simulated: equal";
  sol.reproduced = true;
  input.solutions.push_back(sol);
  const std::string html = report_html(input);

  XmlDoc x;
  x.doc.reset(xmlReadMemory(html.data(), static_cast<int>(html.size()), "report.html", nullptr,
                            XML_PARSE_NONET | XML_PARSE_HUGE));
  ASSERT_TRUE(x.doc) << "report.html is not well-formed XML";
  // The front: the three non-dominated members, the selected one clickable.
  EXPECT_EQ(x.count("//s:svg[@id='front-1-2']//s:circle"), 3);
  EXPECT_EQ(x.count("//s:svg[@id='front-1-2']//s:circle[@data-solution='longest-jump']"), 1);
  EXPECT_EQ(x.count("//s:svg[@id='front-1-2']//s:text[.='J1 distance (m)']"), 1);
  EXPECT_EQ(x.count("//s:svg[@id='front-1-2']//s:text[.='J2 effort (dimensionless)']"), 1);
  EXPECT_EQ(x.count("//s:svg[@id='hypervolume']//s:polyline"), 1);
  EXPECT_EQ(x.count("//s:svg[@id='archive-size']//s:polyline"), 1);
  // The facts: the failures by reason.
  EXPECT_EQ(x.count("//h:table[@class='failures']//h:td[.='the knee at # deg is # deg past its "
                    "range']"),
            1);
  // The facts: the backups, as history.csv's last row counts them.
  EXPECT_EQ(x.count("//h:tr[h:th='backups of straggling tasks' and h:td='21']"), 1);
  // The solution's section and its four figures.
  const std::string section = "//h:section[@id='solution-longest-jump']";
  EXPECT_EQ(x.count(section + "//h:div[@id='landing-longest-jump']//s:g[@class='figure']"), 1);
  EXPECT_EQ(x.count(section + "//h:canvas[@id='animation-longest-jump']"), 1);
  EXPECT_EQ(x.count(section + "//h:script[@id='anim-data-longest-jump']"), 1);
  EXPECT_EQ(x.count(section + "//h:div[@id='activations-longest-jump']/h:div/s:svg"), 11);
  EXPECT_EQ(x.count(section + "//s:svg[@id='joint-forces-longest-jump']//s:polyline"), 3);
  // And the script, whole.
  EXPECT_EQ(x.count("//h:script[contains(., 'function show(name)')]"), 1);
}

TEST(ReportPage, LightHasTheFrontAndNoSolution) {
  RunRecord run;
  run.dir = "/tmp/run";
  run.config = longjump_config({v1::DISTANCE, v1::EFFORT});
  run.info = problem_info(run.config);
  run.archive = {{1, {6.0, 5.0}, 0.2, "aa"}};
  PageInput input;
  input.run = &run;
  input.light = true;
  const std::string html = report_html(input);
  XmlDoc x;
  x.doc.reset(xmlReadMemory(html.data(), static_cast<int>(html.size()), "report.html", nullptr,
                            XML_PARSE_NONET));
  ASSERT_TRUE(x.doc);
  EXPECT_EQ(x.count("//s:svg[@id='front-1-2']//s:circle"), 1);
  EXPECT_EQ(x.count("//s:svg[@id='hypervolume']"), 1);
  EXPECT_EQ(x.count("//h:section[@class='solution']"), 0);
  EXPECT_EQ(x.count("//h:p[@id='kind' and contains(., 'light report')]"), 1);
}

}  // namespace
}  // namespace longjump::report
