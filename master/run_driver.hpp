// The run driver: owns one optimisation run from its effective config to its outputs, and runs
// only its lifecycle. It asks SPEA2 for a generation's genomes (spea2::next_population), has a
// BatchEvaluator evaluate them (the MasterService's workers, or InProcessEvaluator), hands the
// results back for the next archive (spea2::select_next_archive), and after every generation
// writes a checkpoint, archive.csv, history.csv and failures.csv (docs/design.md §4, §7, §8),
// service.json (how it was served), and every `report_every` generations a light report.html;
// a finished run ends with the full report (master/report/report.hpp). It logs each FAILED
// evaluation at warn when its generation completes, in task order (the first few of a reason class
// in full, then counts: FailureTally), and ends with a summary of the failures by class. With
// --metrics it serves Prometheus metrics while it runs (master/metrics_publisher.hpp).
//
// Determinism: generation g draws only from Rng(seed, g); results are placed by batch index, never
// by arrival order; the evaluation cache and the partial results of an interrupted generation are
// checkpointed. So the outputs are byte-identical whatever the worker count, crashes or resumes.
//
// Must never: simulate but through InProcessEvaluator when RunOptions::in_process asks (the final
// report runs the worker binary for that), or write anything outside the run's output directory.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>

#include "common/config.hpp"
#include "master/curve_server.hpp"

namespace longjump {

struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;
  unsigned local_workers = 0;               // embedded worker processes to spawn
  unsigned worker_slots = 1;                // slots each local worker runs
  std::string worker_log_level = "info";    // passed to local workers (warn under a status line)
  std::string worker_log_format = "text";   // passed to local workers
  std::string bind_endpoint;                // where the ROUTER binds
  // --endpoint-file FILE: where the master writes the endpoint its workers can connect to
  // (`tcp://HOST:PORT`, this machine's name for a wildcard address, the port bound), once it
  // holds the output directory's lock; removed when it exits. Empty: none. For workers that
  // find their master through a shared file system (deploy/slurm/task.sh).
  std::filesystem::path endpoint_file;
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT / SIGTERM
  // A light report.html (front and hypervolume) every this many generations; 0: none. The run
  // writes the full report (re-simulating the selected solutions) when it ends, whatever this is.
  unsigned report_every = 5;
  // CURVE on the ROUTER (--curve-secret-key, --curve-authorized); local workers then get an
  // ephemeral key pair of their own, made at start and let in from memory.
  std::optional<CurveServerSettings> curve;
  // --metrics HOST:PORT: where to serve Prometheus metrics (master/metrics/server.hpp); empty:
  // nowhere. Bound with the endpoint, before anything is written.
  std::string metrics_address;
  // Evaluate in this process (InProcessEvaluator), one genome after another, with no socket and
  // no worker; the archive is the one workers would give. For tests and tools that link the run
  // driver (it is not a flag of longjump-master); refused with metrics_address.
  bool in_process = false;
  // Off a terminal (where there is no status line), a line on the generation under way once
  // nothing has been printed for this long: a generation of landings on one machine takes
  // minutes, which a log read by a cluster user would otherwise pass in silence. 0: never.
  double quiet_progress_interval_s = 60.0;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True if out_dir holds a run, begun (a checkpoint) or finished (archive.csv): what a new run
/// refuses to overwrite, and what --resume-if-present continues.
bool holds_run(const std::filesystem::path& out_dir);

/// Runs (or resumes) to the last generation, or until *stop, when it checkpoints and returns.
/// Returns the process exit code. Throws RunError / ConfigError / CheckpointError on bad input,
/// before anything in out_dir is overwritten.
int run_optimisation(const RunConfig& effective, const RunOptions& options);

}  // namespace longjump
