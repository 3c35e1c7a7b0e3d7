// One evaluation interface (master/batch_evaluator.hpp): a run evaluated in the master's own
// process (InProcessEvaluator, RunOptions::in_process) has the archive, history (but for its pace
// columns) and failures of the same run served to local workers over the wire. Evaluation is a
// pure function of (config, genome), and the run driver places results by batch index, so
// nothing but how the genomes travel may differ.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <regex>
#include <sstream>

#include "common/config.hpp"
#include "master/run_driver.hpp"
#include "tests/integration/harness.hpp"

namespace longjump::it {
namespace {

class SerialRun : public IntegrationTest {
 protected:
  // The run in `distributed`, run again in process into DIR/<name> from the config it wrote.
  fs::path rerun_in_process(const fs::path& distributed, const std::string& name) {
    const RunConfig effective = parse_textproto(read_file(distributed / "config.textproto"),
                                                (distributed / "config.textproto").string());
    RunOptions options;
    options.out_dir = dir() / name;
    options.in_process = true;
    options.report_every = 0;
    EXPECT_EQ(run_optimisation(effective, options), 0);
    return options.out_dir;
  }
};

TEST_F(SerialRun, ZdtOneInProcessHasTheArchiveOfTwoWorkers) {
  RunSpec spec;
  spec.seed = 11;
  spec.generations = 30;
  const fs::path distributed = reference_run("workers2", spec);
  ASSERT_FALSE(HasFailure());
  const fs::path serial = rerun_in_process(distributed, "in_process");
  expect_same_results(distributed, serial);
  EXPECT_EQ(read_file(serial / "config.textproto"), read_file(distributed / "config.textproto"));
  // Nothing served it: no worker joined.
  EXPECT_NE(read_file(serial / "service.json").find("\"workers_joined\": 0"), std::string::npos)
      << read_file(serial / "service.json");
}

// The long jump itself, its flight alone (sand.mode NONE: a landing costs seconds), so that the
// test stays short: the model's decoding, the simulation and the objectives' senses all go
// through both paths.
TEST_F(SerialRun, TheLongJumpsFlightInProcessHasTheArchiveOfTwoWorkers) {
  const fs::path distributed = dir() / "workers2";
  auto master =
      run_master("workers2",
                 {"--preset", "quick", "--sand", "none", "--population", "8", "--generations", "3",
                  "--seed", "5", "--local-workers", "2", "--out", distributed.string()},
                 120s);
  ASSERT_TRUE(master->status().ok()) << master->describe();
  const fs::path serial = rerun_in_process(distributed, "in_process");
  expect_same_results(distributed, serial);
}

// The objectives' senses through the whole driver (SPEA2 minimises; the long jump's distance is
// maximised, its effort minimised): the archive's front, its rows of fitness below 1, must be
// mutually nondominated as the objectives are meant (Zitzler, Laumanns & Thiele 2001: the
// archive holds the nondominated set). Had the driver minimised the distance, its front would be
// a curve along which a longer jump costs less effort, each point dominated by the next.
TEST_F(SerialRun, TheLongJumpsFrontIsNondominatedWithTheDistanceMaximised) {
  RunConfig layered = load_preset("quick");
  layered.mutable_sand()->set_mode(v1::NONE);
  layered.set_population(12);
  layered.set_generations(8);
  layered.set_seed(3);
  RunOptions options;
  options.out_dir = dir() / "run";
  options.in_process = true;
  options.report_every = 0;
  ASSERT_EQ(run_optimisation(make_effective(layered), options), 0);
  std::istringstream csv(read_file(options.out_dir / "archive.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line, "rank,distance_m,effort,fitness,genome");
  std::vector<std::pair<double, double>> front;  // (distance, effort)
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string rank, distance, effort, fitness;
    std::getline(row, rank, ',');
    std::getline(row, distance, ',');
    std::getline(row, effort, ',');
    std::getline(row, fitness, ',');
    if (std::stod(fitness) < 1) front.emplace_back(std::stod(distance), std::stod(effort));
  }
  ASSERT_GE(front.size(), 2u) << "a front of one point shows nothing";
  for (const auto& [d1, e1] : front) {
    for (const auto& [d2, e2] : front) {
      const bool dominates = d1 >= d2 && e1 <= e2 && (d1 > d2 || e1 < e2);
      EXPECT_FALSE(dominates) << "(" << d1 << " m, " << e1 << ") dominates (" << d2 << " m, " << e2
                              << ")";
    }
  }
}

// Off a terminal a slow generation is not silent: once stdout has been quiet for
// quiet_progress_interval_s, a line says how far the generation under way has got. zdt1 with
// 40 ms evaluations, 6 a generation, and the interval 0.05 s: lines "generation g/2  k/6
// evaluated" before each generation's own line, with k counting up; none with the interval 0.
TEST_F(SerialRun, AQuietRunSaysHowFarItsGenerationHasGotOffATerminal) {
  RunConfig layered = load_preset("zdt1");
  layered.set_population(6);
  layered.set_generations(2);
  layered.set_benchmark_delay_ms(40);
  const RunConfig effective = make_effective(layered);
  const auto run_capturing_stdout = [&](const std::string& name, double interval_s) {
    RunOptions options;
    options.out_dir = dir() / name;
    options.in_process = true;
    options.report_every = 0;
    options.quiet_progress_interval_s = interval_s;
    const fs::path captured = dir() / (name + ".stdout");
    std::fflush(stdout);
    const int saved = ::dup(1);
    const int file = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(file, 1);
    ::close(file);
    const int status = run_optimisation(effective, options);
    std::fflush(stdout);
    ::dup2(saved, 1);
    ::close(saved);
    EXPECT_EQ(status, 0);
    return read_file(captured);
  };
  const std::string quiet = run_capturing_stdout("interval", 0.05);
  const std::regex progress(R"(generation (\d)/2  (\d)/6 evaluated  ETA \S+  workers 0  failed 0)");
  std::istringstream lines(quiet);
  std::string line;
  int progress_lines = 0, last_generation = 0, last_done = -1, generation_lines = 0;
  for (std::smatch m; std::getline(lines, line);) {
    if (std::regex_search(line, m, progress)) {
      const int generation = std::stoi(m[1]), done = std::stoi(m[2]);
      EXPECT_EQ(generation, generation_lines + 1) << line;  // the generation under way
      if (generation == last_generation) {
        EXPECT_GE(done, last_done) << line;
      }
      last_generation = generation;
      last_done = done;
      ++progress_lines;
    } else if (line.starts_with("generation ")) {
      ++generation_lines;
    }
  }
  EXPECT_EQ(generation_lines, 2) << quiet;
  // 0.24 s a generation, a line after each quiet 0.05 s: several; the bound leaves room for a
  // slow machine.
  EXPECT_GE(progress_lines, 2) << quiet;
  EXPECT_EQ(run_capturing_stdout("never", 0).find("evaluated"), std::string::npos);
}

}  // namespace
}  // namespace longjump::it
