// `longjump-master report DIR` and the run driver's reports (README "The report"): reads the run
// directory, re-simulates the selected solutions into DIR/solutions/<name>/ with the worker
// binary, checks their objectives against archive.csv, and writes DIR/report.html atomically.
// A light report (during a run) re-simulates nothing and shows the front and the hypervolume.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace longjump::report {

struct ReportOptions {
  bool light = false;
  std::filesystem::path worker_binary;  // empty: longjump-worker next to this executable
  unsigned jobs = 1;                    // simulations at a time
};

struct ReportSummary {
  std::filesystem::path file;
  std::vector<std::string> solutions;   // the directory names simulated, in report order
  std::vector<std::string> mismatches;  // solutions whose objectives differ (or that failed)
};

/// Throws ReportError if DIR holds no readable run. A solution that cannot be simulated is
/// reported in its section and in `mismatches`, with a warning logged naming it.
ReportSummary write_report(const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace longjump::report
