// The run's report from a real short run (README "The report"): the run writes a light report
// during the run and the full one at its end; `longjump-master report DIR` rewrites it with every
// figure, re-simulating the selected solutions, whose objectives must equal the archive's; and
// headless Chromium renders it, the script drawing the animation, into a screenshot that is not
// blank.
//
// One run serves the three: ReportRun makes it (a CTest fixture, FIXTURES_SETUP), the other two
// read it (FIXTURES_REQUIRED), in LONGJUMP_REPORT_RUN_DIR. The run is `--preset quick` with
// population 3, 2 generations and 1 s simulated (the landing's first 0.3 s), about 2 minutes on
// 2 cores, the report's re-simulations included.
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xpath.h>
#include <libxml/xpathInternals.h>
#include <png.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "tests/integration/harness.hpp"

#ifndef LONGJUMP_REPORT_RUN_DIR
#error "LONGJUMP_REPORT_RUN_DIR must name the directory of the report's run"
#endif

namespace longjump::it {
namespace {

const fs::path kRun = LONGJUMP_REPORT_RUN_DIR;

const xmlChar* xml(const char* text) {
  return reinterpret_cast<const xmlChar*>(text);
}

// report.html parsed as XML, queried by XPath with the XHTML and SVG namespaces as h: and s:.
class XmlPage {
 public:
  explicit XmlPage(const std::string& text)
      : doc_(xmlReadMemory(text.data(), static_cast<int>(text.size()), "report.html", nullptr,
                           XML_PARSE_NONET | XML_PARSE_HUGE),
             xmlFreeDoc) {}
  bool ok() const { return doc_ != nullptr; }
  std::vector<std::string> values(const std::string& xpath) const {
    std::unique_ptr<xmlXPathContext, decltype(&xmlXPathFreeContext)> ctx(
        xmlXPathNewContext(doc_.get()), xmlXPathFreeContext);
    xmlXPathRegisterNs(ctx.get(), xml("h"), xml("http://www.w3.org/1999/xhtml"));
    xmlXPathRegisterNs(ctx.get(), xml("s"), xml("http://www.w3.org/2000/svg"));
    std::unique_ptr<xmlXPathObject, decltype(&xmlXPathFreeObject)> result(
        xmlXPathEvalExpression(xml(xpath.c_str()), ctx.get()), xmlXPathFreeObject);
    std::vector<std::string> out;
    if (!result || !result->nodesetval) return out;
    for (int i = 0; i < result->nodesetval->nodeNr; ++i) {
      xmlChar* content = xmlNodeGetContent(result->nodesetval->nodeTab[i]);
      out.emplace_back(content ? reinterpret_cast<const char*>(content) : "");
      xmlFree(content);
    }
    return out;
  }
  std::size_t count(const std::string& xpath) const { return values(xpath).size(); }

 private:
  std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)> doc_;
};

// archive.csv's rows by genome: the objective fields as written.
std::map<std::string, std::vector<std::string>> archive_by_genome(const fs::path& run) {
  std::map<std::string, std::vector<std::string>> rows;
  auto csv = parse_csv(read_file(run / "archive.csv"));
  EXPECT_GE(csv.size(), 2u);
  if (csv.empty()) return rows;
  EXPECT_EQ(csv[0],
            (std::vector<std::string>{"rank", "distance_m", "effort", "fitness", "genome"}));
  for (std::size_t i = 1; i < csv.size(); ++i) rows[csv[i].back()] = {csv[i][1], csv[i][2]};
  return rows;
}

// Every file and link under `root`, relative, with its size or target, sorted.
std::vector<std::string> tree_listing(const fs::path& root) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), root).string();
    if (it->is_symlink()) {
      out.push_back(rel + " -> " + fs::read_symlink(it->path()).string());
    } else if (it->is_regular_file()) {
      out.push_back(rel + " " + std::to_string(it->file_size()));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

class ReportTest : public IntegrationTest {
 protected:
  // The solutions' section names, in page order.
  static std::vector<std::string> solution_names(const XmlPage& page) {
    std::vector<std::string> names;
    for (auto id : page.values("//h:section[@class='solution']/@id"))
      names.push_back(id.substr(std::string("solution-").size()));
    return names;
  }

  // A report of a copy of the run, started and then stopped by `sig` once its first simulation
  // runs. Returns the copy; `report` is the stopped process.
  fs::path start_and_stop_a_report(std::unique_ptr<Process>& report, int sig,
                                   std::string& page_before, std::vector<std::string>& listing) {
    const fs::path copy = dir() / "run";
    fs::copy(kRun, copy, fs::copy_options::recursive);
    page_before = read_file(copy / "report.html");
    listing = tree_listing(copy / "solutions");
    report = start_master("report", {"report", copy.string(), "--jobs", "1"});
    // The first simulation has started once its log exists (in solutions.partial/, which takes
    // solutions/' place only once every one has been simulated).
    const auto started = std::chrono::steady_clock::now();
    bool simulating = false;
    while (!simulating && std::chrono::steady_clock::now() - started < 120s && report->running()) {
      std::error_code ec;
      for (fs::recursive_directory_iterator it(copy / "solutions.partial", ec), end;
           !ec && it != end; it.increment(ec)) {
        simulating = simulating || it->path().filename() == "simulate.log";
      }
      std::this_thread::sleep_for(20ms);
    }
    EXPECT_TRUE(simulating) << report->describe();
    ::kill(report->pid(), sig);
    return copy;
  }
};

TEST_F(ReportTest, ARunWritesALightReportDuringTheRunAndTheFullOneAtItsEnd) {
  fs::remove_all(kRun);
  fs::create_directories(kRun.parent_path());
  const fs::path config = kRun.string() + ".textproto";
  write_file(config,
             "base_preset: \"quick\"\nsimulation { duration_s: 1.0 control_duration_s: 1.0 }\n");
  auto master =
      start_master("run", {"--config", config.string(), "--population", "3", "--generations", "2",
                           "--local-workers", "2", "--report-every", "1", "--out", kRun.string()});
  ASSERT_TRUE(wait_for_generation(*master, 1, 600s)) << master->describe();
  // Written before generation 1's progress line, and generation 2 takes a minute more.
  const XmlPage light(read_file(kRun / "report.html"));
  ASSERT_TRUE(light.ok()) << "the light report is not well-formed XML";
  EXPECT_EQ(light.count("//h:p[@id='kind' and contains(., 'light report')]"), 1u);
  EXPECT_GE(light.count("//s:svg[@id='front-1-2']//s:circle"), 1u);
  EXPECT_EQ(light.count("//s:svg[@id='hypervolume']//s:polyline"), 1u);
  EXPECT_EQ(light.count("//h:section[@class='solution']"), 0u);

  master->wait(900s);
  ASSERT_TRUE(master->status().ok()) << master->describe();
  EXPECT_NE(master->stdout_text().find("report: " + (kRun / "report.html").string()),
            std::string::npos)
      << master->describe();
  const XmlPage full(read_file(kRun / "report.html"));
  ASSERT_TRUE(full.ok());
  EXPECT_EQ(full.count("//h:p[@id='kind' and contains(., 'full report')]"), 1u);
  EXPECT_GE(full.count("//h:section[@class='solution']"), 1u);
}

TEST_F(ReportTest, CommandWritesEveryFigureAndTheSolutionsReproduceTheArchive) {
  ASSERT_TRUE(fs::exists(kRun / "archive.csv")) << "no run in " << kRun << " (ReportRun first)";
  auto report = start_master("report", {"report", kRun.string(), "--jobs", "2"});
  report->wait(600s);
  ASSERT_TRUE(report->status().ok()) << report->describe();
  EXPECT_NE(report->stdout_text().find("each reproducing the archive's objectives"),
            std::string::npos)
      << report->describe();

  const std::string html = read_file(kRun / "report.html");
  EXPECT_LT(html.size(), 15u << 20) << "the report is too large to open comfortably";
  const XmlPage page(html);
  ASSERT_TRUE(page.ok()) << "report.html is not well-formed XML";
  EXPECT_EQ(page.count("//h:p[@id='kind' and contains(., 'full report')]"), 1u);
  // The front with its axes and units, the selected points clickable; the history.
  EXPECT_GE(page.count("//s:svg[@id='front-1-2']//s:circle"), 1u);
  EXPECT_EQ(page.count("//s:svg[@id='front-1-2']//s:text[.='J1 distance (m)']"), 1u);
  EXPECT_EQ(page.count("//s:svg[@id='front-1-2']//s:text[.='J2 effort (dimensionless)']"), 1u);
  EXPECT_EQ(page.count("//s:svg[@id='hypervolume']//s:polyline"), 1u);
  EXPECT_EQ(page.count("//s:svg[@id='archive-size']//s:polyline"), 1u);
  // The facts: the config's hash, the checkpoint's the same.
  const auto hash = page.values("//h:tr[h:th='config hash']/h:td");
  ASSERT_EQ(hash.size(), 1u);
  EXPECT_TRUE(std::regex_search(hash[0], std::regex("^[0-9a-f]{64} \\(the newest checkpoint's\\)")))
      << hash[0];
  EXPECT_EQ(page.count("//h:tr[h:th='workers']/h:td[contains(., '2 local')]"), 1u);

  const auto names = solution_names(page);
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "longest-jump");
  const auto archive = archive_by_genome(kRun);
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const std::string s = "//h:section[@id='solution-" + name + "']";
    EXPECT_EQ(page.count("//s:circle[@data-solution='" + name + "']"), 1u) << "not on the front";
    EXPECT_EQ(page.count(s + "/h:p[@class='ok' and contains(., 'bit for bit')]"), 1u);
    // The landing: the stick figures over the sand, the mark.
    EXPECT_GE(page.count(s + "//h:div[@id='landing-" + name + "']//s:g[@class='figure']"), 5u);
    EXPECT_EQ(page.count(s + "//h:div[@id='landing-" + name + "']//s:line[@class='mark']"), 1u);
    // When it ended, and whether at rest (objectives.json's `end`).
    EXPECT_EQ(page.count(s + "//h:div[@id='landing-" + name +
                         "']/h:p[contains(., 'The simulation ended at')]"),
              1u);
    // The animation: its canvas, and data with the body in every frame and sand to draw.
    EXPECT_EQ(page.count(s + "//h:canvas[@id='animation-" + name + "']"), 1u);
    const auto data = page.values(s + "//h:script[@id='anim-data-" + name + "']");
    ASSERT_EQ(data.size(), 1u);
    const auto j = nlohmann::json::parse(data[0]);
    ASSERT_GE(j["frames"].size(), 10u);
    ASSERT_GE(j["sand"].size(), 5u);
    for (const auto& f : j["frames"]) EXPECT_EQ(f["body"].size(), 3 * j["segments"].size());
    for (const auto& sand : j["sand"]) {
      const std::string text = sand.get<std::string>();
      EXPECT_GT(text.size(), 8000u);   // a thousand disks or more
      EXPECT_EQ(text.size() % 8, 0u);  // 6 bytes a disk, in base64
    }
    // The lower-limb activations, one chart per muscle, and the hip, knee and ankle forces.
    EXPECT_EQ(page.count(s + "//h:div[@id='activations-" + name + "']//s:svg"), 11u);
    EXPECT_EQ(page.count(s + "//h:div[@id='activations-" + name + "']//s:polyline[@points!='']"),
              11u);
    EXPECT_EQ(page.count(s + "//s:svg[@id='joint-forces-" + name + "']//s:polyline"), 3u);

    // The files, and their objectives: the archive's row, to the last bit.
    const fs::path dir = kRun / "solutions" / name;
    for (const char* file : {"motion.sto", "motion.mot", "activations.sto", "joint_forces.sto",
                             "landing.svg", "landing_sequence.svg", "sand.pvd"})
      EXPECT_TRUE(fs::exists(dir / file)) << dir / file;
    std::string genome = read_file(dir / "genome.hex");
    genome.erase(genome.find_last_not_of("\n") + 1);
    ASSERT_EQ(archive.count(genome), 1u) << "solutions/" << name << " is no archive member";
    const auto objectives = nlohmann::json::parse(read_file(dir / "objectives.json"));
    EXPECT_EQ(objectives["status"], "OK");
    EXPECT_EQ(objectives["objectives"]["distance_m"].get<double>(),
              std::stod(archive.at(genome)[0]));
    EXPECT_EQ(objectives["objectives"]["effort"].get<double>(), std::stod(archive.at(genome)[1]));
  }
}

// The pixels of a PNG as RGBA, with libpng's simplified API.
std::vector<unsigned char> read_png(const fs::path& path, unsigned& width, unsigned& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
  image.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) return {};
  width = image.width;
  height = image.height;
  return pixels;
}

// Debian's chromium (deploy/install-deps.sh), or "" when it is not installed.
fs::path chromium_binary() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(p)) return p;
  return {};
}

// Ctrl-C during the report's re-simulations (at the end of a long run, or `report DIR`) stops
// it: its simulations are killed and waited for, it says it was interrupted, and it exits at
// once rather than when every landing has been simulated. On a copy of the run, which the other
// tests read.
// `report DIR` while a run is writing DIR (its light report, its outputs) is refused, naming the
// run's process, and changes nothing there: the two would write the same report.html and
// solutions/. (Found by review: report removed solutions/ and shared the master's temporary file.)
TEST_F(ReportTest, TheCommandIsRefusedOnTheDirectoryOfALiveRun) {
  RunSpec spec;
  spec.local_workers = 0;  // the run waits for workers, holding its directory
  std::string endpoint;
  const fs::path out = dir() / "live";
  auto master = start_bound_master(spec, out, endpoint);
  ASSERT_FALSE(HasFailure());
  const auto before = snapshot_tree(out);
  auto report = start_master("report", {"report", out.string()});
  report->wait(30s);
  EXPECT_EQ(report->status().code, 2) << report->describe();
  for (const std::string& needle :
       {"in use by another longjump-master (pid " + std::to_string(master->pid()) + ")",
        std::string("run report after it ends")}) {
    EXPECT_NE(report->stderr_text().find(needle), std::string::npos)
        << needle << ": " << report->describe();
  }
  EXPECT_TRUE(snapshot_tree(out) == before) << "a refused report changed files in " << out;
  master->signal(SIGINT);
  EXPECT_TRUE(master->wait(20s).ok()) << master->describe();
}

// A run already complete when its master starts (a container restarted after the run's end, the
// command run again) keeps its full report rather than simulating its solutions again; one that
// extends the run writes a new one.
TEST_F(ReportTest, ACompleteRunStartedAgainKeepsItsFullReport) {
  const fs::path out = dir() / "run";
  const std::vector<std::string> args = {
      "--preset",        "zdt1", "--population",       "10", "--out", out.string(),
      "--local-workers", "1",    "--resume-if-present"};
  std::vector<std::string> first = args;
  first.insert(first.end(), {"--generations", "3"});
  ASSERT_TRUE(run_master("first", first)->status().ok());
  const std::string report = read_file(out / "report.html");
  const auto written = fs::last_write_time(out / "report.html");
  auto again = run_master("again", first);
  ASSERT_TRUE(again->status().ok()) << again->describe();
  EXPECT_NE(again->stdout_text().find("(kept: the run was already complete"), std::string::npos)
      << again->describe();
  EXPECT_EQ(fs::last_write_time(out / "report.html"), written);
  EXPECT_EQ(read_file(out / "report.html"), report);
  std::vector<std::string> longer = args;
  longer.insert(longer.end(), {"--generations", "4"});
  auto extended = run_master("extended", longer);
  ASSERT_TRUE(extended->status().ok()) << extended->describe();
  EXPECT_EQ(extended->stdout_text().find("(kept:"), std::string::npos) << extended->describe();
  EXPECT_NE(read_file(out / "report.html").find("The full report after generation 4 of 4."),
            std::string::npos);
}

// Every process whose command line names `copy`, once none has for a moment (bounded).
std::vector<std::string> processes_naming(const fs::path& copy, std::chrono::milliseconds within) {
  std::vector<std::string> left;
  const auto deadline = std::chrono::steady_clock::now() + within;
  do {
    left.clear();
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string cmdline = read_file(e.path() / "cmdline");
      if (cmdline.find(copy.string()) != std::string::npos)
        left.push_back(e.path().string() + " " + cmdline);
    }
    if (left.empty()) break;
    std::this_thread::sleep_for(50ms);
  } while (std::chrono::steady_clock::now() < deadline);
  return left;
}

// Interrupted (SIGINT) while it simulates, `report` kills its simulations, ends at once saying
// so, and leaves the report before it whole: its page and the solutions that page links to.
TEST_F(ReportTest, AnInterruptedReportKillsItsSimulationsAndSaysSo) {
  ASSERT_TRUE(fs::exists(kRun / "archive.csv")) << "no run in " << kRun << " (ReportRun first)";
  std::unique_ptr<Process> report;
  std::string page_before;
  std::vector<std::string> listing;
  const fs::path copy = start_and_stop_a_report(report, SIGINT, page_before, listing);
  ASSERT_FALSE(HasFailure());
  const auto interrupted = std::chrono::steady_clock::now();
  report->wait(30s);
  EXPECT_LT(std::chrono::steady_clock::now() - interrupted, 5s) << report->describe();
  EXPECT_EQ(report->status().code, 2) << report->describe();
  EXPECT_NE(report->stderr_text().find("interrupted by a signal"), std::string::npos)
      << report->describe();
  // No simulate process of the copy is left: every /proc/PID/cmdline naming it is gone.
  for (const auto& p : processes_naming(copy, 0ms)) ADD_FAILURE() << "left running: " << p;
  // Before 2026-12-24 the solutions were emptied first, leaving a full page whose links led
  // nowhere, which a master restarted on the finished run then kept.
  EXPECT_EQ(read_file(copy / "report.html"), page_before);
  EXPECT_EQ(tree_listing(copy / "solutions"), listing);
  EXPECT_FALSE(listing.empty());
}

// A master killed outright (SIGKILL: the OOM killer, an expired grace period) while its report
// simulates takes its simulations with it (before, they ran on, writing into directories the
// next report empties and fills again).
TEST_F(ReportTest, AReportKilledOutrightLeavesNoSimulationRunning) {
  ASSERT_TRUE(fs::exists(kRun / "archive.csv")) << "no run in " << kRun << " (ReportRun first)";
  std::unique_ptr<Process> report;
  std::string page_before;
  std::vector<std::string> listing;
  const fs::path copy = start_and_stop_a_report(report, SIGKILL, page_before, listing);
  ASSERT_FALSE(HasFailure());
  report->wait(10s);
  EXPECT_TRUE(report->status().signaled) << report->describe();
  for (const auto& p : processes_naming(copy, 10s)) ADD_FAILURE() << "left running: " << p;
  EXPECT_EQ(read_file(copy / "report.html"), page_before);
  EXPECT_EQ(tree_listing(copy / "solutions"), listing);
}

TEST_F(ReportTest, HeadlessChromiumRendersEveryFigureAndTheScreenshotIsNotBlank) {
  const fs::path chromium = chromium_binary();
  if (chromium.empty())
    GTEST_SKIP() << "no /usr/bin/chromium: install Debian's chromium (deploy/install-deps.sh)";
  ASSERT_TRUE(fs::exists(kRun / "report.html")) << "no report in " << kRun << " (ReportRun first)";
  // The page alone, away from its run: it must need nothing but itself.
  fs::copy_file(kRun / "report.html", dir() / "report.html");
  const std::string url = "file://" + (dir() / "report.html").string();
  const std::vector<std::string> common = {"--headless", "--no-sandbox", "--disable-gpu",
                                           "--hide-scrollbars",
                                           "--user-data-dir=" + (dir() / "profile").string()};
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--dump-dom", url});
  auto dump = start(chromium, "dump", args);
  dump->wait(120s);
  ASSERT_TRUE(dump->status().ok()) << dump->describe();
  const std::string dom = dump->stdout_text();

  // The names from the page itself, then every figure in the DOM Chromium built.
  const XmlPage page(read_file(dir() / "report.html"));
  const auto names = solution_names(page);
  ASSERT_FALSE(names.empty());
  for (const char* id : {"front-1-2", "hypervolume", "archive-size", "facts"})
    EXPECT_NE(dom.find("id=\"" + std::string(id) + "\""), std::string::npos) << id;
  for (const auto& name : names) {
    for (const std::string prefix :
         {"solution-", "landing-", "animation-", "anim-data-", "activations-", "joint-forces-"})
      EXPECT_NE(dom.find("id=\"" + prefix + name + "\""), std::string::npos) << prefix + name;
  }
  // The script ran: the first solution shown, the others hidden, its first frame drawn.
  const std::regex drawn("id=\"animation-" + names.front() +
                         "\"[^>]*data-disks-drawn=\"([0-9]+)\"|data-disks-drawn=\"([0-9]+)\"[^>]*"
                         "id=\"animation-" +
                         names.front() + "\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, drawn)) << "the animation drew nothing";
  EXPECT_GT(std::stoul(m[1].matched ? m[1].str() : m[2].str()), 100u);
  EXPECT_EQ(std::regex_search(dom, std::regex("id=\"solution-" + names.front() + "\" hidden")),
            false);
  for (std::size_t i = 1; i < names.size(); ++i)
    EXPECT_TRUE(std::regex_search(dom, std::regex("id=\"solution-" + names[i] + "\" hidden")))
        << names[i] << " is not hidden";

  args = common;
  args.insert(args.end(),
              {"--window-size=1200,1600", "--screenshot=" + (dir() / "report.png").string(), url});
  auto shot = start(chromium, "screenshot", args);
  shot->wait(120s);
  ASSERT_TRUE(shot->status().ok()) << shot->describe();
  unsigned width = 0, height = 0;
  const auto pixels = read_png(dir() / "report.png", width, height);
  ASSERT_FALSE(pixels.empty()) << "the screenshot is no PNG";
  EXPECT_EQ(width, 1200u);
  EXPECT_EQ(height, 1600u);
  std::size_t inked = 0;
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i + 3 < pixels.size(); i += 4) {
    const unsigned r = pixels[i], g = pixels[i + 1], b = pixels[i + 2];
    if (r + g + b < 3 * 235) ++inked;
    colours.insert(r << 16 | g << 8 | b);
  }
  // Text, tables and charts: a blank (or all-error) page has neither the ink nor the colours.
  EXPECT_GT(inked, pixels.size() / 4 / 50) << "under 2 % of the screenshot is drawn";
  EXPECT_GT(colours.size(), 50u);
}

}  // namespace
}  // namespace longjump::it
