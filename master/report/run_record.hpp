// What a run directory says about its run, read back from the files the run driver writes
// (docs/design.md §4): config.textproto, archive.csv, history.csv, failures.csv, service.json and
// the newest checkpoint (for the config hash it was run under). The report is made from this
// alone, so `longjump-master report DIR` sees exactly what a finished or running run wrote.
//
// Must never: write anything, or need the run to be finished (a running run's files are whole:
// each is written atomically).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "common/problem_info.hpp"
#include "longjump/v1/checkpoint.pb.h"
#include "master/failure_tally.hpp"

namespace longjump::report {

class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A row of archive.csv.
struct ArchiveRow {
  unsigned rank = 0;
  std::vector<double> objectives;  // the problem's own units and senses; NaN for a failed member
  double fitness = 0;              // SPEA2 F: below 1 for the non-dominated members
  std::string genome_hex;
  bool valid() const;
  bool on_front() const { return valid() && fitness < 1.0; }
};

/// service.json: how the run's latest master process was served (not results).
struct ServiceFacts {
  unsigned local_workers = 0;
  std::uint64_t workers_connected = 0;  // when it was last written
  std::uint64_t workers_joined = 0;
  std::uint64_t workers_lost = 0;
  std::uint64_t tasks_redispatched = 0;
};

struct RunRecord {
  std::filesystem::path dir;
  RunConfig config;
  ProblemInfo info;
  std::string config_hash;      // of config.textproto, hex
  std::string checkpoint_hash;  // as the newest checkpoint records it; empty without one
  // The newest checkpoint's config and config.textproto differ in a field that changes results
  // (result_differences); a hash that differs only in `generations` or `service` (a run resumed
  // to another length) does not.
  bool checkpoint_results_differ = false;
  std::vector<ArchiveRow> archive;
  std::vector<v1::HistoryRow> history;
  std::uint64_t failure_count = 0;
  std::vector<ClassCount> failures_by_class;  // most frequent first
  std::optional<ServiceFacts> service;        // absent if service.json is
  std::vector<std::string> warnings;          // what could not be read, said in the report
};

/// The whole file; throws ReportError if it cannot be read.
std::string read_text(const std::filesystem::path& path);

/// Reads DIR. Throws ReportError if DIR holds no run (no config.textproto or archive.csv) or
/// a file does not parse; a missing optional file (service.json, checkpoints) is a warning.
/// `known_checkpoint_hash`: the newest checkpoint's config hash, if the caller knows it (see
/// ReportOptions); when it is config.textproto's the checkpoints are not read.
RunRecord read_run(const std::filesystem::path& dir, const std::string& known_checkpoint_hash = "");

/// Writes DIR/service.json (atomically). The run driver's half of ServiceFacts.
void write_service_facts(const std::filesystem::path& dir, const ServiceFacts& facts);

}  // namespace longjump::report
