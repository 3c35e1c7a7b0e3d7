// longjump-master: runs an optimisation (docs/design.md §2).
//   longjump-master [--config FILE] [--preset NAME] [--problem P] [--population N] ... [--out DIR]
//                   [--resume | --resume-if-present] [--local-workers N] [--bind ENDPOINT]
//                   [--endpoint-file FILE]
//                   [--report-every N] [--metrics HOST:PORT] [--log-format text|json]
//                   [--curve-secret-key FILE --curve-authorized DIR | --insecure]
//   longjump-master report DIR [--jobs N]
//   longjump-master keygen DIR
// Flags override the config file, which overrides the preset. Every flag that sets a config field
// has the field's name. Bad input is refused before anything runs or is written.
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

#include "common/config.hpp"
#include "common/config_files.hpp"
#include "common/logging.hpp"
#include "common/open_file_limit.hpp"
#include "common/stop_signal.hpp"
#include "master/checkpoint_store.hpp"
#include "master/curve_server.hpp"
#include "master/keygen_command.hpp"
#include "master/output_lock.hpp"
#include "master/report/report.hpp"
#include "master/report/run_record.hpp"
#include "master/run_driver.hpp"
#include "worker/evaluator.hpp"

namespace {

std::uint32_t to_u32(const std::string& field, std::int64_t value) {
  if (value < 0 || value > std::numeric_limits<std::uint32_t>::max()) {
    throw longjump::ConfigError(field + " = " + std::to_string(value) +
                                " is not allowed (allowed: a whole number from 0 to 4294967295; "
                                "see --help for the field's range)");
  }
  return static_cast<std::uint32_t>(value);
}

// The config flags, each named after its field.
struct ConfigFlags {
  std::string problem, objectives, mutation_rate, sand;
  std::int64_t population = 0, archive_size = 0, generations = 0, bits_per_gene = 0;
  std::int64_t benchmark_delay_ms = 0, density_k = 0;
  std::uint64_t seed = 0;
  double crossover_rate = 0;
  std::vector<double> hypervolume_reference;
  std::map<std::string, CLI::Option*> options;

  void add_to(CLI::App& app) {
    options["problem"] =
        app.add_option("--problem", problem, "longjump, zdt1, zdt2, zdt3, zdt4, zdt6, dtlz2");
    options["objectives"] = app.add_option("--objectives", objectives,
                                           "longjump objectives: distance,effort[,joint_load]");
    options["population"] =
        app.add_option("--population", population, "population size (1 to 100000)");
    options["archive_size"] =
        app.add_option("--archive-size", archive_size, "archive size (default: population)");
    options["generations"] = app.add_option("--generations", generations,
                                            "evaluated populations, the initial one included");
    options["seed"] = app.add_option("--seed", seed, "random seed of the run");
    options["crossover_rate"] = app.add_option("--crossover-rate", crossover_rate,
                                               "two-point crossover probability per pair, 0 to 1");
    options["mutation_rate"] = app.add_option("--mutation-rate", mutation_rate,
                                              "bit-flip probability per bit, 0 to 1, or 1/L");
    options["bits_per_gene"] =
        app.add_option("--bits-per-gene", bits_per_gene, "bits per control value (1 to 32)");
    options["benchmark_delay_ms"] =
        app.add_option("--benchmark-delay-ms", benchmark_delay_ms,
                       "benchmark problems: extra sleep per evaluation, ms");
    options["density_k"] =
        app.add_option("--density-k", density_k,
                       "SPEA2 density neighbour k; 0 = floor(sqrt(population + archive))");
    options["hypervolume_reference"] =
        app.add_option("--hypervolume-reference", hypervolume_reference,
                       "reference point, one value per objective")
            ->delimiter(',');
    options["sand"] = app.add_option("--sand", sand, "sand.mode: floating, full, none, rft");
  }
  bool given(const std::string& field) const { return options.at(field)->count() > 0; }

  longjump::RunConfig to_layer() const {
    longjump::RunConfig c;
    if (given("problem")) c.set_problem(longjump::parse_problem_name(problem));
    if (given("objectives")) {
      for (const auto o : longjump::parse_objective_list(objectives)) c.add_objectives(o);
    }
    if (given("population")) c.set_population(to_u32("population", population));
    if (given("archive_size")) c.set_archive_size(to_u32("archive_size", archive_size));
    if (given("generations")) c.set_generations(to_u32("generations", generations));
    if (given("seed")) c.set_seed(seed);
    if (given("crossover_rate")) c.set_crossover_rate(crossover_rate);
    if (given("mutation_rate")) c.set_mutation_rate(mutation_rate);
    if (given("bits_per_gene")) c.set_bits_per_gene(to_u32("bits_per_gene", bits_per_gene));
    if (given("benchmark_delay_ms"))
      c.set_benchmark_delay_ms(to_u32("benchmark_delay_ms", benchmark_delay_ms));
    if (given("density_k")) c.set_density_k(to_u32("density_k", density_k));
    for (const double v : hypervolume_reference) c.add_hypervolume_reference(v);
    if (given("sand")) c.mutable_sand()->set_mode(longjump::parse_sand_mode(sand));
    return c;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"longjump-master: SPEA2 optimisation of the long-jump landing, served to workers"};
  app.require_subcommand(0, 1);
  std::string config_path, preset, out_dir, bind, log_level = "info";
  bool resume = false, resume_if_present = false;
  unsigned local_workers = std::max(1u, std::thread::hardware_concurrency());
  ConfigFlags flags;
  app.add_option("--config", config_path, "config file (protobuf text format)");
  app.add_option("--preset", preset,
                 "preset to start from (default: the problem's own, else paper-case1)");
  flags.add_to(app);
  app.add_option("--out", out_dir, "output directory (default: results/<preset>-seed<S>)");
  auto* resume_flag =
      app.add_flag("--resume", resume, "continue the run in --out from its newest good checkpoint");
  // One command for "start or continue" (a container or batch job restarted with the same args).
  app.add_flag("--resume-if-present", resume_if_present,
               "--resume if --out holds a run, else start a new one")
      ->excludes(resume_flag);
  app.add_option("--local-workers", local_workers, "worker processes to spawn on this machine")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  app.add_option("--bind", bind,
                 "endpoint to listen on (default tcp://127.0.0.1:* with local workers only); "
                 "beyond loopback it needs CURVE or --insecure");
  std::string endpoint_file;
  app.add_option("--endpoint-file", endpoint_file,
                 "write the endpoint workers can connect to (tcp://HOST:PORT) to FILE once the "
                 "run's directory is locked; removed when the master exits")
      ->type_name("FILE");
  unsigned report_every = 5;
  app.add_option("--report-every", report_every,
                 "rewrite a light report.html (front, hypervolume) every N generations; 0: never")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->capture_default_str();
  // Transport security (README "Security").
  std::string curve_secret_key, curve_authorized;
  bool insecure = false;
  app.add_option("--curve-secret-key", curve_secret_key,
                 "CURVE: the master's secret.key (from keygen); encrypts the endpoint and lets in "
                 "only the workers whose public keys are in --curve-authorized")
      ->type_name("FILE");
  app.add_option("--curve-authorized", curve_authorized,
                 "CURVE: directory of the worker public keys let in (*.key files), re-read while "
                 "the master runs: add or remove a file to let a worker in or keep it out")
      ->type_name("DIR");
  app.add_flag("--insecure", insecure,
               "allow a --bind reachable from the network without CURVE: anyone who reaches it "
               "can take tasks and send results");
  auto* keygen = app.add_subcommand(
      "keygen", "write a new CURVE key pair: DIR/public.key and DIR/secret.key (mode 0600)");
  std::string keygen_dir;
  keygen
      ->add_option("DIR", keygen_dir, "where to write them (created if missing; never overwritten)")
      ->required();
  std::string log_format_name = "text", metrics_address;
  app.add_option("--log-format", log_format_name,
                 "text, or json: one JSON object per line (local workers log alike)")
      ->capture_default_str();
  app.add_option("--metrics", metrics_address,
                 "serve Prometheus metrics at http://HOST:PORT/metrics (PORT 0: any free port, "
                 "logged); off by default");
  auto* report = app.add_subcommand(
      "report", "write DIR/report.html, re-simulating the selected solutions into DIR/solutions/");
  std::string report_dir;
  unsigned report_jobs = std::max(1u, std::thread::hardware_concurrency());
  report->add_option("DIR", report_dir, "the run's output directory (its --out)")->required();
  report->add_option("--jobs", report_jobs, "simulations at a time")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  CLI11_PARSE(app, argc, argv);

  if (keygen->parsed()) return longjump::run_keygen(keygen_dir);
  longjump::LogFormat log_format = longjump::LogFormat::kText;
  if (report->parsed()) {
    try {
      log_format = longjump::parse_log_format(log_format_name);
      longjump::setup_logging("master", log_level, log_format);
      longjump::report::ReportOptions options;
      options.jobs = report_jobs;
      options.stop = &longjump::install_stop_signals();
      if (!std::filesystem::is_directory(report_dir))
        throw longjump::RunError(report_dir + " is not a directory (a run's --out)");
      // A live run rewrites report.html and solutions/ itself: one writer at a time.
      const longjump::OutputLock lock(
          report_dir,
          "its report.html is rewritten as it runs (--report-every) and in full at its end; run "
          "report after it ends");
      const auto summary = longjump::report::write_report(report_dir, options);
      if (summary.solutions.empty()) {
        std::printf("report: %s (no solution to simulate)\n", summary.file.c_str());
      } else {
        std::printf("report: %s (%zu solutions re-simulated%s)\n", summary.file.c_str(),
                    summary.solutions.size(),
                    summary.mismatches.empty() ? ", each reproducing the archive's objectives"
                                               : "; some not reproduced: see the warnings");
      }
      return 0;
    } catch (const std::exception& e) {
      longjump::print_error(log_format, "master", "longjump-master report", e.what());
      return 2;
    }
  }

  try {
    log_format = longjump::parse_log_format(log_format_name);
    longjump::setup_logging("master", log_level, log_format);
    longjump::ConfigSources sources{preset, config_path, flags.to_layer()};
    longjump::ResolvedConfig resolved = longjump::resolve_config(sources);
    const auto default_out = [&] {
      return "results/" + resolved.preset + "-seed" + std::to_string(resolved.effective.seed());
    };
    const std::filesystem::path out = out_dir.empty() ? default_out() : out_dir;
    if (resume_if_present) resume = longjump::holds_run(out);
    // `--out DIR --resume` alone continues the run as it was configured: its effective config is
    // the base, and any flags given on top must agree with the checkpoint (checked later).
    if (resume && config_path.empty() && std::filesystem::exists(out / "config.textproto")) {
      sources.config_path = (out / "config.textproto").string();
      if (preset.empty()) sources.preset.clear();
      resolved = longjump::resolve_config(sources);
    }
    const longjump::RunConfig& effective = resolved.effective;
    longjump::validate_problem(effective);  // builds the model: every bad number is found now

    if (local_workers == 0 && bind.empty()) {
      throw longjump::ConfigError(
          "--local-workers 0 needs --bind ENDPOINT (e.g. tcp://0.0.0.0:5555) for remote workers");
    }
    longjump::RunOptions options;
    options.out_dir = out;
    options.resume = resume;
    options.local_workers = local_workers;
    options.bind_endpoint = bind.empty() ? "tcp://127.0.0.1:*" : bind;
    options.curve = longjump::load_curve_server(curve_secret_key, curve_authorized);
    longjump::check_bind_security(options.bind_endpoint, options.curve.has_value(), insecure);
    options.stop = &longjump::install_stop_signals();
    options.worker_log_level = log_level;
    options.worker_log_format = log_format_name;
    options.report_every = report_every;
    options.endpoint_file = endpoint_file;
    options.metrics_address = metrics_address;
    // Held connections must not leave the run without descriptors for its checkpoints.
    spdlog::debug("open files: at most {}", longjump::raise_open_file_limit());
    return longjump::run_optimisation(effective, options);
  } catch (const longjump::ConfigError& e) {
    longjump::print_error(log_format, "master", "longjump-master", e.what());
  } catch (const longjump::RunError& e) {
    longjump::print_error(log_format, "master", "longjump-master", e.what());
  } catch (const longjump::CheckpointError& e) {
    longjump::print_error(log_format, "master", "longjump-master", e.what());
  } catch (const std::exception& e) {
    longjump::print_error(log_format, "master", "longjump-master", e.what());
  }
  return 2;
}
