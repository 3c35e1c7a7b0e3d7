#include "master/run_driver.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "common/curve_socket.hpp"
#include "common/genome.hpp"
#include "common/logging.hpp"
#include "common/problem_info.hpp"
#include "common/rng.hpp"
#include "common/status_line.hpp"
#include "common/utf8_text.hpp"
#include "master/checkpoint_store.hpp"
#include "master/endpoint_file.hpp"
#include "master/failure_tally.hpp"
#include "master/in_process_evaluator.hpp"
#include "master/local_workers.hpp"
#include "master/master_service.hpp"
#include "master/memory_limit.hpp"
#include "master/metrics/server.hpp"
#include "master/metrics_publisher.hpp"
#include "master/output_lock.hpp"
#include "master/outputs.hpp"
#include "master/report/report.hpp"
#include "master/report/run_record.hpp"
#include "master/run_state.hpp"
#include "master/spea2/hypervolume.hpp"
#include "master/spea2/spea2.hpp"

namespace longjump {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--:--";
  const auto s = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

// The embedded workers' keys (README "Security"): one ephemeral pair, made now, held in memory,
// let in besides --curve-authorized's keys, and passed to the workers in their environment. It
// dies with this master: nothing to create, protect or clean up on disk.
std::vector<std::string> let_local_workers_in(CurveServerSettings& curve) {
  CurveClientKeys keys;
  keys.server_public_z85 = curve.keys.public_z85;
  keys.own = generate_key_pair();
  curve.also_authorized[keys.own.public_z85] = "the local workers' key";
  return curve_client_environment(keys);
}

v1::Evaluation evaluation_of(const std::string& genome, const v1::Result& result,
                             const std::string& worker) {
  v1::Evaluation e;
  e.set_genome(genome);
  e.set_valid(result.status() == v1::OK);
  if (e.valid()) *e.mutable_objectives() = result.objectives();
  e.set_error(result.error());
  e.mutable_evaluated_by()->set_task_id(result.task_id());
  e.mutable_evaluated_by()->set_attempt(result.attempt());
  e.mutable_evaluated_by()->set_worker(worker);
  return e;
}

std::string gigabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GB", static_cast<double>(bytes) / 1e9);
  return text;
}

// A population the master could evaluate but not select from would fail at the end of its first
// generation with a bare std::bad_alloc, or be killed; and every resume the same way.
void check_selection_fits_in_memory(const RunConfig& c) {
  const std::size_t n = std::size_t{c.population()} + c.archive_size();
  const std::uint64_t need = spea2::selection_peak_bytes(n);
  const MemoryLimit have = memory_limit();
  if (need > have.bytes) {
    throw RunError("population " + std::to_string(c.population()) + " + archive_size " +
                   std::to_string(c.archive_size()) + ": SPEA2's selection holds " +
                   std::to_string(n) + " x " + std::to_string(n) + " matrices of about " +
                   gigabytes(need) + ", more than the " + gigabytes(have.bytes) + " that " +
                   have.source + " allows (lower population or archive_size)");
  }
}

class Run {
 public:
  Run(const RunConfig& effective, const RunOptions& options)
      : config_(effective),
        options_(options),
        hash_(config_hash(effective)),
        info_(problem_info(effective)),
        store_(options.out_dir / "checkpoints", effective.service().checkpoints_kept()),
        metrics_(options.metrics_address.empty() ? nullptr : &metrics_board_,
                 problem_name(effective.problem()), hash_) {}

  int execute() {
    check_selection_fits_in_memory(config_);
    // On a terminal, the generation under way as a status line, the log above it; before any
    // thread logs (keep_logs_above swaps the logger's sinks).
    if (StatusLine::wanted(stdout)) {
      status_ = std::make_shared<StatusLine>(stdout);
      keep_logs_above(status_);
    }
    if (options_.in_process) {
      if (!options_.metrics_address.empty())
        throw RunError("in-process evaluation serves no metrics (they describe workers)");
      prepare_directory();
      InProcessEvaluator evaluator(config_);  // for the long jump, settles the bed here
      return lifecycle(evaluator, nullptr, nullptr);
    }
    // Bind first: a bad or busy endpoint is refused before anything is written.
    std::unique_ptr<MasterService> bound;
    std::optional<CurveServerSettings> curve = options_.curve;
    std::vector<std::string> worker_env;
    if (curve && options_.local_workers > 0) worker_env = let_local_workers_in(*curve);
    try {
      bound = std::make_unique<MasterService>(options_.bind_endpoint, config_.service(),
                                              curve ? &*curve : nullptr);
    } catch (const zmq::error_t& e) {
      throw RunError("--bind " + options_.bind_endpoint + ": " + e.what() +
                     " (allowed: an endpoint this host can listen on, e.g. tcp://0.0.0.0:5555, "
                     "tcp://127.0.0.1:*, ipc:///tmp/longjump.sock)");
    }
    MasterService& service = *bound;
    if (!options_.metrics_address.empty()) {
      metrics_.publish(service, true);  // the run's name before the first scrape
      metrics_server_ = start_metrics_server(options_.metrics_address, metrics_board_);
    }
    prepare_directory();
    service.serve_config(hash_, config_);
    spdlog::info("master listening on {}", service.endpoint());
    const EndpointFile endpoint_file(options_.endpoint_file, service.endpoint());
    publish_generation(&service);
    std::unique_ptr<LocalWorkerPool> pool;
    if (options_.local_workers > 0) {
      // Local workers write to this terminal too, where their lines would tear the status line:
      // there they log only warnings and errors unless asked for more.
      const std::string worker_level =
          status_ && options_.worker_log_level == "info" ? "warn" : options_.worker_log_level;
      std::vector<std::string> args = {"--slots",      std::to_string(options_.worker_slots),
                                       "--log-level",  worker_level,
                                       "--log-format", options_.worker_log_format};
      pool = std::make_unique<LocalWorkerPool>(sibling_worker_binary(), service.endpoint(),
                                               options_.local_workers, args, worker_env);
    }
    return lifecycle(service, &service, pool.get());
  }

 private:
  // The run from its first generation to be done (or resumed) to its end or an interruption,
  // whoever evaluates: `service` and `pool` are null when the evaluation is in process.
  int lifecycle(BatchEvaluator& evaluator, MasterService* service, LocalWorkerPool* pool) {
    const auto started = Clock::now();
    const bool complete_at_start = state_.completed >= config_.generations();
    const double elapsed_before = state_.history.empty() ? 0.0 : state_.history.back().elapsed_s();
    const auto elapsed = [&] {
      return elapsed_before + std::chrono::duration<double>(Clock::now() - started).count();
    };

    while (state_.completed < config_.generations()) {
      if (!run_generation(evaluator, service, pool, elapsed)) {
        save_checkpoint();
        if (service) service->shutdown_workers("master interrupted");
        if (pool) pool->stop(std::chrono::milliseconds(3000));
        say(fmt::format(
            "interrupted after {} of {} generations; {} results of generation {} kept.\n"
            "resume with: longjump-master --out {} --resume\n",
            state_.completed, config_.generations(), state_.in_progress.size(),
            state_.completed + 1, options_.out_dir.string()));
        if (status_) status_->clear();
        return 0;
      }
    }
    stop_unless_written("the run's outputs", [&] {
      write_outputs(options_.out_dir, info_, state_.archive, state_.history, state_.failures);
      write_service_facts(service, pool);
    });
    if (service) {
      metrics_.publish(*service, true);
      const auto& counters = service->scheduler_counters();
      const std::string by_reason = service->drops().totals_text();
      spdlog::info(
          "service: {} frames dropped{}, {} workers rejected, {} workers joined, {} lost, {} "
          "tasks re-dispatched, {} task backups, {} late results, {} unusable results, {} "
          "workers quarantined, {} task leases expired",
          service->drops().total(), by_reason.empty() ? "" : " (" + by_reason + ")",
          service->stats().rejected_workers, counters.workers_joined, counters.workers_lost,
          counters.redispatched, counters.backups, counters.late_results, counters.rejected_results,
          counters.workers_quarantined, counters.leases_expired);
      service->shutdown_workers("run complete");
    }
    if (pool) pool->stop(std::chrono::milliseconds(3000));
    if (status_) status_->clear();
    say(fmt::format("done: {} generations, {} evaluations.\n", config_.generations(),
                    state_.history.back().evaluations()));
    print_failure_summary();
    say(fmt::format("results: {}\n  archive: {}\n  history: {}\n  failures: {}\n",
                    options_.out_dir.string(), (options_.out_dir / "archive.csv").string(),
                    (options_.out_dir / "history.csv").string(),
                    (options_.out_dir / "failures.csv").string()));
    // The loop has ended: from here /healthz stays healthy through the report's re-simulations,
    // which publish nothing.
    metrics_board_.finishing("writing the report");
    // After the workers have gone, so that the re-simulations have the machine's cores. A run
    // already complete when this master started (a restarted container, the command run again)
    // keeps its full report: its archive is the same, and so would be the report.
    if (complete_at_start &&
        report::holds_full_report(options_.out_dir, state_.completed, config_.generations())) {
      say(
          fmt::format("report: {} (kept: the run was already complete; `longjump-master report "
                      "{}` writes it again)\n",
                      (options_.out_dir / "report.html").string(), options_.out_dir.string()));
    } else {
      write_report(false);
    }
    return 0;
  }

  void prepare_directory() {
    lock_ = std::make_unique<OutputLock>(options_.out_dir);  // before reading or writing there
    if (options_.resume) {
      auto loaded = store_.load_newest();
      if (!loaded) {
        throw RunError("--resume: no checkpoint in " + (options_.out_dir / "checkpoints").string() +
                       " (start the run without --resume)");
      }
      for (const auto& w : loaded->warnings) spdlog::warn("skipped corrupt checkpoint {}", w);
      const std::string differences = result_differences(loaded->checkpoint.config(), config_);
      if (!differences.empty()) {
        throw RunError(
            "--resume: the config differs from the checkpointed run in fields that "
            "change results:\n" +
            differences + "use the same config (see " +
            (options_.out_dir / "config.textproto").string() + ") or another --out");
      }
      if (loaded->checkpoint.completed_generations() > config_.generations()) {
        throw RunError("--resume: generations = " + std::to_string(config_.generations()) +
                       " is less than the " +
                       std::to_string(loaded->checkpoint.completed_generations()) +
                       " generations already completed");
      }
      state_ = from_checkpoint(loaded->checkpoint);
      // The failures before the interruption were logged then: counted again, not logged.
      for (const auto& f : state_.failures) tally_.add(f.reason());
      tally_.take_unshown();
      spdlog::info("resuming from {} ({} of {} generations done)", loaded->path.string(),
                   state_.completed, config_.generations());
    } else if (holds_run(options_.out_dir)) {
      throw RunError(options_.out_dir.string() +
                     " already holds a run; pass --resume to continue it, or choose another --out");
    }
    fs::create_directories(options_.out_dir / "checkpoints");
    write_file_atomically(options_.out_dir / "config.textproto", to_textproto(config_));
  }

  spea2::GenerationSettings generation_settings() const {
    spea2::GenerationSettings g;
    g.population = config_.population();
    g.archive_size = config_.archive_size();
    g.density_k = config_.density_k();
    g.variation.crossover_rate = config_.crossover_rate();
    g.variation.mutation_rate = mutation_rate_value(config_, info_.layout.total_bits());
    return g;
  }

  std::vector<Bits> next_population() const {
    Rng rng(config_.seed(), state_.completed);
    std::vector<spea2::ArchiveMember> archive;
    // Generation 0 starts from random genomes, whatever a resumed state holds.
    if (state_.completed != 0) {
      for (const auto& member : state_.archive)
        archive.push_back(
            {unpack_bits(member.genome(), info_.layout.total_bits()), member.fitness()});
    }
    return spea2::next_population(generation_settings(), info_.layout.total_bits(), archive, rng);
  }

  // Returns false when interrupted (the partial results are then in state_.in_progress).
  template <typename Elapsed>
  bool run_generation(BatchEvaluator& evaluator, const MasterService* service,
                      LocalWorkerPool* pool, const Elapsed& elapsed) {
    const auto generation_start = Clock::now();
    const std::vector<Bits> population = next_population();
    std::vector<std::string> genomes;
    for (const auto& bits : population) genomes.push_back(pack_bits(bits));

    // Each distinct genome is evaluated once: from the cache, from an interrupted attempt at this
    // generation, or by the workers.
    std::vector<std::optional<v1::Evaluation>> evaluated(genomes.size());
    std::map<std::string, std::size_t> first_index;
    std::vector<std::string> to_dispatch;
    std::vector<std::size_t> dispatch_index;
    std::uint64_t hits = 0;
    std::uint64_t reused = 0;
    for (std::size_t i = 0; i < genomes.size(); ++i) {
      if (const v1::Evaluation* c = state_.cache.find(genomes[i])) {
        evaluated[i] = *c;
        ++hits;
      } else if (first_index.count(genomes[i]) != 0) {
        ++hits;  // a duplicate within this generation; filled in below
      } else {
        first_index[genomes[i]] = i;
        if (const auto p = state_.in_progress.find(genomes[i]); p != state_.in_progress.end()) {
          evaluated[i] = p->second;
          ++reused;
        } else {
          to_dispatch.push_back(genomes[i]);
          dispatch_index.push_back(i);
        }
      }
    }

    BatchHooks hooks;
    hooks.should_stop = [&] { return options_.stop != nullptr && options_.stop->load(); };
    metrics_.add_cache_hits(hits);
    std::size_t done = 0;
    auto next_status = Clock::now();
    const auto status = [&] {
      next_status = Clock::now() + std::chrono::milliseconds(250);
      show_status(service, done, to_dispatch.size(), evaluated.size() - to_dispatch.size(),
                  elapsed());
    };
    // Off a terminal: a plain line once stdout has been quiet for the interval.
    const auto quiet_interval = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(options_.quiet_progress_interval_s));
    hooks.tick = [&] {
      if (pool) pool->supervise();
      if (service) metrics_.publish(*service);
      if (status_ && Clock::now() >= next_status) status();  // the ETA and workers move on
      if (!status_ && options_.quiet_progress_interval_s > 0 &&
          Clock::now() - last_said_ >= quiet_interval) {
        say(progress_text(service, done, to_dispatch.size(), evaluated.size() - to_dispatch.size(),
                          elapsed()) +
            "\n");
      }
    };
    hooks.on_result = [&](std::size_t n) {
      done = n;
      if (status_) status();
    };
    if (status_) status();
    const std::uint64_t backups_before = backups_so_far(service);
    const BatchOutcome outcome = evaluator.evaluate(to_dispatch, hooks);
    // Of this generation only: an interrupted one's are not counted (its row is not written).
    const std::uint64_t backups = backups_so_far(service) - backups_before;
    for (std::size_t j = 0; j < to_dispatch.size(); ++j) {
      if (outcome.results[j]) {
        auto e = evaluation_of(to_dispatch[j], *outcome.results[j], outcome.workers[j]);
        state_.in_progress[e.genome()] = e;
        evaluated[dispatch_index[j]] = std::move(e);
      }
    }
    if (outcome.interrupted) return false;
    const std::size_t failures_before = state_.failures.size();

    // A failure is a genome first evaluated in this generation (a cache hit or a duplicate is
    // not a new one), recorded in task order whatever order the results came in.
    std::vector<std::size_t> new_indices;
    for (const auto& [genome, index] : first_index) {
      if (!state_.cache.contains(genome)) new_indices.push_back(index);
    }
    std::sort(new_indices.begin(), new_indices.end());
    for (const std::size_t index : new_indices) {
      v1::Evaluation& e = *evaluated[index];
      if (!e.valid()) record_failure(static_cast<std::uint32_t>(index), e);
      e.clear_evaluated_by();  // who ran it is not part of the result
      state_.cache.insert(e);
    }
    const std::uint64_t new_failures = state_.failures.size() - failures_before;
    log_unshown_failures();
    for (std::size_t i = 0; i < genomes.size(); ++i) {
      if (!evaluated[i]) evaluated[i] = *evaluated[first_index.at(genomes[i])];
    }
    state_.in_progress.clear();

    evaluator.while_busy([&] {  // the service answers heartbeats meanwhile
      select_archive(evaluated);
      bound_cache(evaluated);
      record_history(to_dispatch.size() + reused, hits, new_failures, backups, elapsed());
      ++state_.completed;
      save_generation();
    });
    stop_unless_written("service.json", [&] { write_service_facts(service, pool); });
    publish_generation(service);  // once history.csv has its row
    if (options_.report_every != 0 && state_.completed % options_.report_every == 0 &&
        state_.completed < config_.generations())
      write_report(true);
    print_progress(service, to_dispatch.size() + reused, generation_start, elapsed());
    return true;
  }

  // A checkpoint that cannot be written (a full disk, a file size limit, a removed directory)
  // stops the run: generations computed past it would be lost by the next crash. The write is
  // atomic, so the previous checkpoint is intact and the run resumes from it once the cause is
  // fixed; the error says so.
  void save_checkpoint() {
    try {
      const CheckpointPayload payload = checkpoint_payload(config_, hash_, state_);
      store_.write(state_.completed, payload.parts(), *payload.cache_checksum);
    } catch (const std::exception& e) {
      // A failed write leaves no partial file and the checkpoints before it as they were (the
      // newest file need not be one of them: a rename done before a directory fsync failed).
      throw RunError(fmt::format(
          "the checkpoint of generation {} was not written: {}. The run stops; the checkpoints "
          "written before it in {} are unchanged. Free the space (or fix the cause) and resume "
          "with: longjump-master --out {} --resume",
          state_.completed, e.what(), (options_.out_dir / "checkpoints").string(),
          options_.out_dir.string()));
    }
  }

  // A result file that cannot be written stops the run like a checkpoint that cannot (above),
  // saying how to go on: the checkpoint of the generation is written, and a resume writes the
  // files again from it.
  template <typename Write>
  void stop_unless_written(const std::string& what, Write&& write) const {
    try {
      write();
    } catch (const std::exception& e) {
      throw RunError(fmt::format(
          "{} of generation {} were not written: {}. The run stops; its checkpoint of that "
          "generation is written, so resume with: longjump-master --out {} --resume",
          what, state_.completed, e.what(), options_.out_dir.string()));
    }
  }

  // The checkpoint, then the output files; either failing stops the run (save_checkpoint).
  void save_generation() {
    save_checkpoint();
    stop_unless_written("the outputs", [&] {
      write_outputs(options_.out_dir, info_, state_.archive, state_.history, state_.failures);
    });
  }

  // The generation just completed (or resumed from) and its hypervolume, published at once.
  void publish_generation(const MasterService* service) {
    metrics_.set_generation(state_.completed,
                            state_.history.empty() ? 0.0 : state_.history.back().hypervolume());
    if (service) metrics_.publish(*service, true);
  }

  static std::uint64_t backups_so_far(const MasterService* service) {
    return service ? service->scheduler_counters().backups : 0;
  }
  static std::size_t workers_of(const MasterService* service) {
    return service ? service->worker_count() : 0;
  }

  // In process: all zero (no worker served the run).
  void write_service_facts(const MasterService* service, const LocalWorkerPool* pool) const {
    report::ServiceFacts facts;
    facts.local_workers = pool ? static_cast<unsigned>(pool->pids().size()) : 0;
    if (service) {
      facts.workers_connected = service->worker_count();
      facts.workers_joined = service->scheduler_counters().workers_joined;
      facts.workers_lost = service->scheduler_counters().workers_lost;
      facts.tasks_redispatched = service->scheduler_counters().redispatched;
    }
    report::write_service_facts(options_.out_dir, facts);
  }

  // A report that cannot be written is logged and the run goes on: it is a view of the results,
  // which are already on disk.
  void write_report(bool light) const {
    report::ReportOptions o;
    o.light = light;
    o.stop = options_.stop;
    if (light) o.known_checkpoint_hash = hash_;  // save_generation has just written it
    o.jobs = options_.local_workers != 0 ? options_.local_workers
                                         : std::max(1u, std::thread::hardware_concurrency());
    try {
      const auto summary = report::write_report(options_.out_dir, o);
      if (!light) {
        say(fmt::format("report: {}{}\n", summary.file.string(),
                        summary.mismatches.empty()
                            ? ""
                            : " (some solutions were not reproduced: see the warnings above)"));
      }
    } catch (const std::exception& e) {
      spdlog::warn(
          "report.html not written: {}{}", e.what(),
          light ? "" : "; `longjump-master report " + options_.out_dir.string() + "` writes it");
    }
  }

  // Logs a FAILED evaluation of the generation in progress (state_.completed + 1) in full, or
  // only counts it once its reason's class has been shown often enough (FailureTally).
  void record_failure(std::uint32_t task, const v1::Evaluation& e) {
    v1::Failure f;
    f.set_generation(state_.completed + 1);
    f.set_task(task);
    f.set_attempt(e.evaluated_by().attempt());
    f.set_worker(e.evaluated_by().worker());
    f.set_reason(e.error());
    f.set_genome(e.genome());
    const FailureTally::Verdict verdict = tally_.add(f.reason());
    if (verdict.show) {
      spdlog::warn(
          "evaluation FAILED: generation {} task {} (id {:#x}) attempt {} on worker {}: {}{}",
          f.generation(), f.task(), e.evaluated_by().task_id(), f.attempt(),
          f.worker().empty() ? "?" : f.worker(), printable_text(f.reason()),
          verdict.last_shown ? " (more of this kind are counted once per generation)" : "");
    }
    state_.failures.push_back(std::move(f));
  }

  void log_unshown_failures() {
    for (const auto& c : tally_.take_unshown()) {
      spdlog::warn("generation {}: {} more failure{}: {}", state_.completed + 1, c.count,
                   c.count == 1 ? "" : "s", printable_text(c.reason_class));
    }
  }

  void print_failure_summary() const {
    if (tally_.total() == 0) {
      say("failures: none\n");
      return;
    }
    std::string lines =
        fmt::format("failures: {} evaluations FAILED, by reason:\n", tally_.total());
    for (const auto& c : tally_.totals())
      lines += fmt::format("  {}  {}\n", c.count, printable_text(c.reason_class));
    say(lines);
  }

  void select_archive(const std::vector<std::optional<v1::Evaluation>>& population) {
    const auto candidate = [&](const v1::Evaluation& e) {
      return spea2::Candidate{to_minimised(info_, {e.objectives().begin(), e.objectives().end()}),
                              e.valid()};
    };
    std::vector<const v1::Evaluation*> pool;
    std::vector<spea2::Candidate> evaluated, archived;
    for (const auto& e : population) {
      pool.push_back(&*e);
      evaluated.push_back(candidate(*e));
    }
    for (const auto& e : state_.archive) {
      pool.push_back(&e);
      archived.push_back(candidate(e));
    }
    const spea2::Selection next =
        spea2::select_next_archive(generation_settings(), evaluated, archived);
    std::vector<v1::Evaluation> archive;
    for (std::size_t s = 0; s < next.survivors.size(); ++s) {
      archive.push_back(*pool[next.survivors[s]]);
      archive.back().set_fitness(next.fitness[s]);
    }
    state_.archive = std::move(archive);
  }

  double archive_hypervolume() const {
    if (config_.hypervolume_reference_size() == 0) return 0.0;
    std::vector<std::vector<double>> front;
    for (const auto& m : state_.archive) {
      if (m.valid() && m.fitness() < 1.0) {
        front.push_back(to_minimised(info_, {m.objectives().begin(), m.objectives().end()}));
      }
    }
    return spea2::hypervolume(
        front, {config_.hypervolume_reference().begin(), config_.hypervolume_reference().end()});
  }

  // RunConfig.max_cached_evaluations: a cache beyond its bound keeps the genomes a next generation
  // likeliest breeds again (the archive's, this generation's), then if need be the first by
  // genome. A rule of the run's state alone, so reruns and resumes trim at the same generations.
  void bound_cache(const std::vector<std::optional<v1::Evaluation>>& evaluated) {
    const std::uint64_t limit = max_cached_evaluations(config_);
    if (state_.cache.size() <= limit) return;
    std::set<std::string> recent;
    for (const auto& e : state_.archive) recent.insert(e.genome());
    for (const auto& e : evaluated) recent.insert(e->genome());
    state_.cache.erase_if([&](const std::string& genome) { return recent.count(genome) == 0; });
    while (state_.cache.size() > limit) state_.cache.erase_last();
    spdlog::debug("evaluation cache trimmed to {} entries (max_cached_evaluations = {})",
                  state_.cache.size(), limit);
  }

  void record_history(std::uint64_t evaluations, std::uint64_t hits, std::uint64_t failures,
                      std::uint64_t backups, double elapsed_s) {
    v1::HistoryRow row;
    const v1::HistoryRow* previous = state_.history.empty() ? nullptr : &state_.history.back();
    row.set_generation(state_.completed + 1);
    row.set_evaluations((previous ? previous->evaluations() : 0) + evaluations);
    row.set_cache_hits((previous ? previous->cache_hits() : 0) + hits);
    row.set_failed((previous ? previous->failed() : 0) + failures);
    row.set_hypervolume(archive_hypervolume());
    row.set_archive_size(static_cast<std::uint32_t>(state_.archive.size()));
    row.set_elapsed_s(elapsed_s);
    row.set_backups((previous ? previous->backups() : 0) + backups);
    state_.history.push_back(row);
  }

  void print_progress(const MasterService* service, std::size_t evaluations,
                      Clock::time_point generation_start, double elapsed_s) const {
    const double generation_s =
        std::chrono::duration<double>(Clock::now() - generation_start).count();
    const auto& row = state_.history.back();
    const double per_generation = elapsed_s / static_cast<double>(state_.completed);
    const double eta =
        per_generation * static_cast<double>(config_.generations() - state_.completed);
    if (status_) status_->clear();  // the generation it showed is over
    say(
        fmt::format("generation {}/{}  evaluations {}  {:.3g} eval/s  workers {}  failed {}  "
                    "hypervolume {:.6f}  ETA {}\n",
                    state_.completed, config_.generations(), row.evaluations(),
                    generation_s > 0 ? static_cast<double>(evaluations) / generation_s : 0.0,
                    workers_of(service), row.failed(), row.hypervolume(), format_duration(eta)));
  }

  // The generation under way, redrawn in place on a terminal (off one, a line when the run has
  // been quiet for a while): its evaluations so far, the workers, the failures and hypervolume
  // so far, and the run's ETA counting this generation's share done.
  void show_status(const MasterService* service, std::size_t done, std::size_t dispatched,
                   std::size_t ready, double elapsed_s) const {
    status_->show(progress_text(service, done, dispatched, ready, elapsed_s));
  }
  std::string progress_text(const MasterService* service, std::size_t done, std::size_t dispatched,
                            std::size_t ready, double elapsed_s) const {
    const std::size_t total = dispatched + ready;
    const double fraction =
        total > 0 ? static_cast<double>(done + ready) / static_cast<double>(total) : 1.0;
    const double generations_done = static_cast<double>(state_.completed) + fraction;
    const double eta = generations_done > 0
                           ? elapsed_s / generations_done *
                                 (static_cast<double>(config_.generations()) - generations_done)
                           : -1.0;
    const auto failed = state_.history.empty() ? 0 : state_.history.back().failed();
    const double hypervolume = state_.history.empty() ? 0.0 : state_.history.back().hypervolume();
    // The most wanted first: a narrow terminal cuts the end.
    return fmt::format(
        "generation {}/{}  {}/{} evaluated  ETA {}  workers {}  failed {}  hypervolume {:.6f}",
        state_.completed + 1, config_.generations(), done + ready, total, format_duration(eta),
        workers_of(service), failed, hypervolume);
  }

  // A line of the run's output on stdout, above the status line if there is one.
  void say(const std::string& text) const {
    last_said_ = Clock::now();
    if (status_) {
      status_->print(text);
      return;
    }
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  }

  RunConfig config_;
  RunOptions options_;
  std::string hash_;
  ProblemInfo info_;
  CheckpointStore store_;
  RunState state_;
  FailureTally tally_;
  std::shared_ptr<StatusLine> status_;                  // on a terminal only
  mutable Clock::time_point last_said_ = Clock::now();  // the last line on stdout
  // Declared in this order so that the server, which reads the board, stops first.
  MetricsBoard metrics_board_;
  MetricsPublisher metrics_;
  std::unique_ptr<MetricsServer> metrics_server_;
  std::unique_ptr<OutputLock> lock_;
};

}  // namespace

bool holds_run(const std::filesystem::path& out_dir) {
  return !CheckpointStore(out_dir / "checkpoints", 1).files().empty() ||
         fs::exists(out_dir / "archive.csv");
}

int run_optimisation(const RunConfig& effective, const RunOptions& options) {
  Run run(effective, options);
  return run.execute();
}

}  // namespace longjump
