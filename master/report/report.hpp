// `longjump-master report DIR` and the run driver's reports (README "The report"): reads the run
// directory, re-simulates the selected solutions into DIR/solutions/<name>/ with the worker
// binary, checks their objectives against archive.csv, and writes DIR/report.html atomically.
// A light report (during a run) re-simulates nothing and shows the front and the hypervolume.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace longjump::report {

struct ReportOptions {
  bool light = false;
  std::filesystem::path worker_binary;  // empty: longjump-worker next to this executable
  unsigned jobs = 1;                    // simulations at a time
  // The config hash of DIR's newest checkpoint, when the caller has just written it (the master's
  // light reports during a run): if it is config.textproto's, the checkpoint is not read again.
  // A run's checkpoint holds its whole evaluation cache, and reading it back every few
  // generations cost the master more than dispatching (bench/RESULTS.md, "Dispatch").
  std::string known_checkpoint_hash;
  // Set by SIGINT / SIGTERM: the re-simulations are killed and ReportError thrown.
  const std::atomic<bool>* stop = nullptr;
};

struct ReportSummary {
  std::filesystem::path file;
  std::vector<std::string> solutions;   // the directory names simulated, in report order
  std::vector<std::string> mismatches;  // solutions whose objectives differ (or that failed)
};

/// Throws ReportError if DIR holds no readable run. A solution that cannot be simulated is
/// reported in its section and in `mismatches`, with a warning logged naming it.
ReportSummary write_report(const std::filesystem::path& dir, const ReportOptions& options);

/// Whether DIR/report.html is the full report after `generation` of `generations`: a run that
/// was complete before its master started (a restarted container, a command run again) keeps it
/// rather than simulating its solutions again.
bool holds_full_report(const std::filesystem::path& dir, std::size_t generation,
                       std::size_t generations);

}  // namespace longjump::report
