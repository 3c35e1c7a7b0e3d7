#include "master/report/report.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <stdio.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "master/checkpoint_store.hpp"
#include "master/local_workers.hpp"
#include "master/report/animation.hpp"
#include "master/report/page.hpp"
#include "master/report/resimulate.hpp"

namespace longjump::report {
namespace {

namespace fs = std::filesystem;

std::string values_text(const ProblemInfo& info, const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < info.objective_columns.size(); ++i) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", v[i]);
    s += (i ? ", " : "") + info.objective_columns[i] + " = " + text;
  }
  return s;
}

// Puts `partial` in the place of `final` (which may not exist), atomically where the file system
// can swap two directories (renameat2's RENAME_EXCHANGE), then removes what was there.
void replace_directory(const fs::path& partial, const fs::path& final) {
  std::error_code ec;
  if (fs::exists(final, ec) &&
      ::renameat2(AT_FDCWD, partial.c_str(), AT_FDCWD, final.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(partial, ec);  // now the old solutions
    return;
  }
  fs::remove_all(final, ec);
  fs::rename(partial, final);
}

// Re-simulates `solutions` (their files and outcome filled in), the aliases as symlinks to the
// first name's directory. They are simulated into solutions.partial/, which takes the place of
// solutions/ only once every one has been: a report interrupted (Ctrl-C, a killed master) leaves
// the solutions and the page of the report before it, which link to each other.
void resimulate(const RunRecord& run, const ReportOptions& options,
                std::vector<SolutionReport>& solutions) {
  const fs::path root = run.dir / "solutions.partial";
  std::error_code ec;
  fs::remove_all(root, ec);  // an interrupted report's
  fs::create_directories(root);
  std::vector<SimulationJob> jobs;
  for (const auto& s : solutions)
    jobs.push_back({s.row.genome_hex, root / s.selection.names.front()});
  const fs::path binary =
      options.worker_binary.empty() ? sibling_worker_binary() : options.worker_binary;
  const auto results =
      run_simulations(binary, run.dir / "config.textproto", jobs, options.jobs, options.stop);
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    SolutionReport& s = solutions[i];
    for (std::size_t a = 1; a < s.selection.names.size(); ++a)
      fs::create_directory_symlink(s.selection.names.front(), root / s.selection.names[a], ec);
    const SimulationResult& r = results[i];
    if (!r.ran || (r.exit_code != 0 && r.exit_code != 1)) {
      s.outcome =
          "not re-simulated: " + binary.string() + " simulate " +
          (r.ran ? "exited with " + std::to_string(r.exit_code) : std::string("did not run")) +
          ": " + r.log;
      continue;
    }
    try {
      s.files = read_solution(jobs[i].out_dir, run.info);
    } catch (const ReportError& e) {
      s.outcome = std::string("re-simulated, but its files cannot be read: ") + e.what();
      continue;
    }
    // Bit for bit: a result is a pure function of (config, genome), on any machine.
    s.reproduced = s.files->status == "OK" && s.files->objectives == s.row.objectives;
    if (s.reproduced) {
      s.outcome = "Re-simulated: the objectives equal the archive's bit for bit (" +
                  values_text(run.info, s.row.objectives) + ").";
    } else {
      s.outcome = "Re-simulated objectives differ from the archive's: simulate gave " +
                  values_text(run.info, s.files->objectives) + " (" + s.files->status +
                  (s.files->error.empty() ? "" : ": " + s.files->error) + "), archive.csv has " +
                  values_text(run.info, s.row.objectives) + ".";
    }
    try {
      s.animation_json = animation_json(run.config, *s.files);
    } catch (const ReportError& e) {
      s.outcome += std::string(" No animation: ") + e.what();
    }
  }
  replace_directory(root, run.dir / "solutions");
}

}  // namespace

ReportSummary write_report(const fs::path& dir, const ReportOptions& options) {
  const RunRecord run = read_run(dir, options.known_checkpoint_hash);
  PageInput input;
  input.run = &run;
  input.light = options.light;
  ReportSummary summary;
  if (!options.light) {
    std::vector<const ArchiveRow*> members;
    std::vector<std::vector<double>> front;
    for (const auto& r : run.archive) {
      if (r.on_front()) {
        members.push_back(&r);
        front.push_back(r.objectives);
      }
    }
    for (const auto& sel : select_solutions(run.config, run.info, front)) {
      input.solutions.push_back({sel, *members[sel.member], std::nullopt, "", "", false});
      summary.solutions.push_back(sel.names.front());
    }
    if (!input.solutions.empty()) resimulate(run, options, input.solutions);
    for (const auto& s : input.solutions) {
      if (s.reproduced) continue;
      summary.mismatches.push_back(s.selection.names.front());
      spdlog::warn("report: solution {} was not reproduced: {}", s.selection.names.front(),
                   s.outcome);
    }
  }
  summary.file = dir / "report.html";
  write_file_atomically(summary.file, report_html(input));
  return summary;
}

bool holds_full_report(const fs::path& dir, std::size_t generation, std::size_t generations) {
  std::ifstream in(dir / "report.html");
  if (!in) return false;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str().find(">" + full_report_caption(generation, generations) + ".") !=
         std::string::npos;
}

}  // namespace longjump::report
