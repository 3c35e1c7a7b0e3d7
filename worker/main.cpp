// longjump-worker: a stateless evaluation process (docs/design.md §2).
//   longjump-worker --connect ENDPOINT [--slots N] [--log-level L] [--log-format text|json]
//                   [--curve-server-key FILE --curve-secret-key FILE]
//   longjump-worker simulate [--config F] [--preset P] (--genome HEX | --zero | --constant A) --out
//   D
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "common/logging.hpp"
#include "common/stop_signal.hpp"
#include "common/wire_limits.hpp"
#include "worker/simulate_command.hpp"
#include "worker/worker_service.hpp"

namespace {

// A worker spawned by an embedded master must not outlive it (the master restarts its own
// workers; orphans would wait forever for a master that is gone).
void follow_parent_if_asked() {
  const char* parent = std::getenv("LONGJUMP_EXIT_WITH_PARENT");
  if (parent == nullptr) return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (std::to_string(getppid()) != parent) longjump::request_stop();  // it died before prctl
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"longjump-worker: evaluates genomes for a longjump master"};
  app.require_subcommand(0, 1);
  longjump::WorkerOptions options;
  std::string log_level = "info";
  app.add_option("--connect", options.connect_endpoint,
                 "master endpoint to connect to, e.g. tcp://master-host:5555");
  app.add_option("--slots", options.slots, "concurrent evaluations (threads)")
      ->check(CLI::Range(1U, longjump::kMaxWorkerSlots))
      ->default_val(1);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->default_val("info");
  std::string curve_server_key, curve_secret_key;  // README "Security"
  app.add_option("--curve-server-key", curve_server_key,
                 "CURVE: the master's public.key (the master runs with --curve-secret-key)")
      ->type_name("FILE");
  app.add_option("--curve-secret-key", curve_secret_key,
                 "CURVE: this worker's secret.key (from `longjump-master keygen DIR`), whose "
                 "public.key is in the master's --curve-authorized DIR")
      ->type_name("FILE");
  std::string log_format_name = "text";
  app.add_option("--log-format", log_format_name, "text, or json: one JSON object per line")
      ->default_val("text");
  auto* simulate = app.add_subcommand("simulate", "one evaluation with full traces (.sto files)");
  longjump::SimulateOptions sim;
  std::string sand;
  double constant = 0;
  simulate->add_option("--config", sim.config.config_path, "config file (protobuf text format)");
  simulate->add_option("--preset", sim.config.preset, "preset to start from (default paper-case1)");
  auto* sand_option = simulate->add_option("--sand", sand, "sand.mode: floating, full, none, rft");
  simulate->add_option("--genome", sim.genome_hex_file,
                       "file holding the genome in hex (archive.csv's genome)");
  simulate->add_flag("--zero", sim.zero, "every muscle activation zero");
  auto* constant_option =
      simulate->add_option("--constant", constant, "every muscle activation at A (0 to 1)");
  simulate->add_option("--out", sim.out_dir, "output directory")->required();
  CLI11_PARSE(app, argc, argv);

  longjump::LogFormat log_format = longjump::LogFormat::kText;
  try {
    log_format = longjump::parse_log_format(log_format_name);
    longjump::setup_logging("worker", log_level, log_format);
  } catch (const std::exception& e) {
    std::cerr << "longjump-worker: " << e.what() << "\n";
    return 2;
  }
  if (simulate->parsed()) {
    // A report's simulation (master/report/resimulate.cpp) ends with the master that started it:
    // SIGTERM's default action, as `simulate` installs no handler.
    if (const char* parent = std::getenv("LONGJUMP_EXIT_WITH_PARENT")) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (std::to_string(getppid()) != parent) {  // it died before prctl
        std::cerr << "longjump-worker simulate: the master that started it is gone\n";
        return 2;
      }
    }
    try {
      if (sand_option->count() > 0)
        sim.config.flags.mutable_sand()->set_mode(longjump::parse_sand_mode(sand));
      if (constant_option->count() > 0) sim.constant = constant;
      return longjump::run_simulate(sim);
    } catch (const std::exception& e) {
      longjump::print_error(log_format, "worker", "longjump-worker simulate", e.what());
      return 2;
    }
  }
  if (options.connect_endpoint.empty()) {
    std::cerr << "longjump-worker: --connect ENDPOINT is required (e.g. tcp://127.0.0.1:5555)\n"
              << app.help();
    return 2;
  }
  try {
    // Refuse a malformed endpoint now, by name, rather than deep inside the service loop.
    zmq::context_t probe_context;
    zmq::socket_t probe(probe_context, zmq::socket_type::dealer);
    probe.set(zmq::sockopt::linger, 0);
    probe.connect(options.connect_endpoint);
  } catch (const zmq::error_t& e) {
    longjump::print_error(
        log_format, "worker", "longjump-worker",
        "--connect " + options.connect_endpoint + ": " + e.what() +
            " (allowed: an endpoint such as tcp://master-host:5555 or ipc:///tmp/longjump.sock)");
    return 2;
  }
  try {
    // The flags, or else the keys an embedded master passes its local workers.
    options.curve = longjump::load_curve_client(curve_server_key, curve_secret_key);
    if (!options.curve) options.curve = longjump::take_curve_client_from_environment();
  } catch (const longjump::CurveKeyError& e) {
    std::cerr << "longjump-worker: error: " << e.what() << "\n";
    return 2;
  }
  const std::atomic<bool>& stop = longjump::install_stop_signals();
  follow_parent_if_asked();
  try {
    return longjump::run_worker(options, stop, nullptr);
  } catch (const std::exception& e) {
    spdlog::critical("worker failed: {}", e.what());
    return 1;
  }
}
