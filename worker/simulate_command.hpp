// `longjump-worker simulate`: one evaluation with full traces, written as OpenSim .sto and .mot
// files, objectives.json, and sand frames as CSV and as VTK files for ParaView (docs/design.md
// §4), for looking at a motion rather than optimising it.
//
// Must never: change what an evaluation computes (it runs the same simulation as a Task).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "common/config_files.hpp"

namespace longjump {

struct SimulateOptions {
  ConfigSources config;
  std::string genome_hex_file;     // --genome
  bool zero = false;               // --zero
  std::optional<double> constant;  // --constant A
  std::filesystem::path out_dir;   // --out
};

/// Runs and writes the files; returns the exit code: 0 OK, 1 the evaluation FAILED exactly as it
/// would in the optimiser (the traces up to the failure and objectives.json with status "FAILED"
/// and the reason as "error" are still written, and the reason goes to stderr too). Throws
/// ConfigError / std::invalid_argument on bad input before anything is written (main: exit 2).
int run_simulate(const SimulateOptions& options);

}  // namespace longjump
