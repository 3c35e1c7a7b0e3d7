// The run's result files (docs/design.md §4): archive.csv, history.csv and failures.csv, written
// atomically so a reader (or `report`) never sees half a file. Their bytes are a pure function of
// the run's results: no timestamps, no host names; numbers in shortest round-trip form. The one
// exception is failures.csv's worker column (and its attempt, which is 0 unless a worker was
// lost): which worker ran a task is not a result.
//
// Must never: hold run state (the driver passes everything in).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/problem_info.hpp"
#include "longjump/v1/checkpoint.pb.h"

namespace longjump {

/// archive.csv: one row per member sorted by objectives (as minimised, then genome); columns
/// rank, the objective columns, fitness, genome (hex). Failed members last, objectives "nan".
std::string archive_csv(const ProblemInfo& info, const std::vector<v1::Evaluation>& archive);

/// history.csv: generation,evaluations,cache_hits,failed,hypervolume,archive_size,elapsed_s,
/// backups. The last two depend on the workers' pace, the others are results.
std::string history_csv(const std::vector<v1::HistoryRow>& history);

/// The text as one CSV field, always in double quotes (a quote inside doubled).
std::string csv_quoted(std::string_view text);

/// The rows of a CSV text (RFC 4180: fields in double quotes may hold commas, line breaks and
/// doubled quotes), each split into fields, the header included. The reader of the files above.
std::vector<std::vector<std::string>> parse_csv(std::string_view csv);

/// failures.csv: generation,task,attempt,worker,reason,genome, one row per FAILED evaluation in
/// the given order (the driver keeps them by generation, then task); worker and reason quoted,
/// genome in hex. Just the header if there were none.
std::string failures_csv(const std::vector<v1::Failure>& failures);

void write_outputs(const std::filesystem::path& out_dir, const ProblemInfo& info,
                   const std::vector<v1::Evaluation>& archive,
                   const std::vector<v1::HistoryRow>& history,
                   const std::vector<v1::Failure>& failures);

}  // namespace longjump
