// docs/design.md §5: workers that stop answering without dying. A worker frozen by SIGSTOP falls
// silent (3 missed heartbeats): its tasks are re-dispatched, and once SIGCONTinued it rejoins and
// drops the results it finished for its lost connection. A worker whose evaluation never returns
// while its heartbeats go on loses the task at its lease (service.task_lease_s). An evaluation
// past max_evaluation_wall_time_s is cut off by the worker and FAILED with a reason. None of it
// changes the results.
#include <signal.h>
#include <sys/ptrace.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <thread>

#include "tests/integration/harness.hpp"

namespace longjump::it {
namespace {

using Clock = std::chrono::steady_clock;

class Stalls : public IntegrationTest {
 protected:
  // Two remote workers of one slot each for `master` (they die with this test should it crash).
  void start_workers(const std::string& endpoint) {
    const std::vector<std::string> env = {"LONGJUMP_EXIT_WITH_PARENT=" +
                                          std::to_string(::getpid())};
    victim_ = start(worker_binary(), "victim", {"--connect", endpoint, "--slots", "1"}, env);
    helper_ = start(worker_binary(), "helper", {"--connect", endpoint, "--slots", "1"}, env);
  }

  // Seconds from `since` until `needle` shows in the master's stderr, or a negative number.
  static double seconds_until(Process& master, const std::string& needle, Clock::time_point since,
                              std::chrono::milliseconds timeout) {
    const bool seen = wait_until(
        [&] { return master.stderr_text().find(needle) != std::string::npos || !master.running(); },
        timeout, 10ms);
    if (!seen || master.stderr_text().find(needle) == std::string::npos) return -1;
    return std::chrono::duration<double>(Clock::now() - since).count();
  }

  // The spec with backups off (service.backup_after: 0) and `service_fields` added: these tests
  // show what the heartbeats and the lease do on their own, which a backup of the stalled task
  // would otherwise pre-empt (tests/integration/test_stragglers.cpp shows the backups).
  RunSpec without_backups(RunSpec spec, const std::string& service_fields = "") {
    const fs::path file = dir() / "service.textproto";
    write_file(file, "service { backup_after: 0 " + service_fields + " }\n");
    spec.extra = {"--config", file.string()};
    return spec;
  }

  std::unique_ptr<Process> victim_, helper_;
};

RunSpec stall_spec(unsigned long long seed) {
  RunSpec spec;
  spec.seed = seed;
  spec.population = 20;
  spec.generations = 25;
  spec.delay_ms = 40;  // 0.8 s a generation on one worker: the stall lands mid-run
  spec.local_workers = 0;
  return spec;
}

RunSpec undisturbed(RunSpec spec) {
  spec.delay_ms = 0;
  spec.local_workers = 2;
  return spec;
}

TEST_F(Stalls, AWorkerFrozenBySigstopLosesItsTasksAndRejoinsWhenContinued) {
  const RunSpec spec = without_backups(stall_spec(61));
  DisturbedRun run = start_disturbed_run(spec, undisturbed(spec));
  ASSERT_FALSE(HasFailure());
  start_workers(run.endpoint);
  ASSERT_TRUE(wait_for_generation(*run.master, 3)) << run.master->describe();

  const auto frozen_at = Clock::now();
  victim_->signal(SIGSTOP);
  const double detected = seconds_until(*run.master, "declared dead", frozen_at, 15s);
  EXPECT_GT(detected, 2.0) << "declared dead before 3 heartbeats were missed";
  EXPECT_LT(detected, 6.0) << run.master->describe();
  // Frozen 8 s in all: well past the heartbeat timeout, while the helper serves alone.
  std::this_thread::sleep_for(8s - (Clock::now() - frozen_at));
  ASSERT_TRUE(run.master->running()) << "the run ended while the worker was frozen; make it longer";
  const unsigned generation_at_thaw = last_generation(run.master->stdout_text());
  victim_->signal(SIGCONT);
  const auto thawed_at = Clock::now();

  // It finds the master silent, reconnects under a new identity and is let in again.
  const bool rejoined = wait_until(
      [&] {
        return count_occurrences(victim_->stderr_text(), "joined master") >= 2 ||
               !run.master->running();
      },
      20s);
  const double rejoin_s = std::chrono::duration<double>(Clock::now() - thawed_at).count();
  EXPECT_TRUE(rejoined && count_occurrences(victim_->stderr_text(), "joined master") >= 2)
      << "the continued worker did not rejoin: " << victim_->describe();

  ASSERT_TRUE(run.master->wait(120s).ok()) << run.master->describe();
  EXPECT_TRUE(victim_->wait(20s).ok()) << victim_->describe();
  EXPECT_TRUE(helper_->wait(20s).ok()) << helper_->describe();
  const std::string err = run.master->stderr_text();
  const auto redispatched = expect_lost_worker_came_back(err);
  const bool dropped_stale =
      victim_->stderr_text().find("results of tasks given on a lost connection") !=
      std::string::npos;
  std::cout << "[ measured ] frozen at generation 3, declared dead after " << detected
            << " s, thawed at generation " << generation_at_thaw << ", rejoined " << rejoin_s
            << " s after SIGCONT, " << redispatched << " tasks re-dispatched, stale results "
            << (dropped_stale ? "dropped by the worker" : "none") << "\n";
  expect_same_results(run.expected, run.out);
}

// The thread ids of `pid`'s threads named `comm`, from /proc.
std::vector<pid_t> threads_named(pid_t pid, const std::string& comm) {
  std::vector<pid_t> found;
  std::error_code ec;
  for (const auto& task :
       fs::directory_iterator(fs::path("/proc") / std::to_string(pid) / "task", ec)) {
    std::string name = read_file(task.path() / "comm");
    if (!name.empty() && name.back() == '\n') name.pop_back();
    if (name == comm) found.push_back(static_cast<pid_t>(std::stoi(task.path().filename())));
  }
  return found;
}

TEST_F(Stalls, AnEvaluationThatNeverReturnsLosesItsTaskAtTheLeaseWhileHeartbeatsGoOn) {
  const RunSpec spec = without_backups(stall_spec(62), "task_lease_s: 2");
  const RunSpec reference = undisturbed(spec);
  DisturbedRun run = start_disturbed_run(spec, reference);
  ASSERT_FALSE(HasFailure());
  start_workers(run.endpoint);
  ASSERT_TRUE(wait_for_generation(*run.master, 3)) << run.master->describe();

  // Stop the victim's evaluation thread alone (a ptrace stop is per thread): its I/O thread goes
  // on sending heartbeats, as a worker stuck in an endless simulation would.
  std::vector<pid_t> evaluation;
  ASSERT_TRUE(wait_until(
      [&] { return (evaluation = threads_named(victim_->pid(), "lj-eval")).size() == 1; }, 5s))
      << "no thread lj-eval in worker " << victim_->pid();
  const pid_t tid = evaluation.front();
  if (::ptrace(PTRACE_SEIZE, tid, nullptr, nullptr) != 0) {
    GTEST_SKIP() << "ptrace(PTRACE_SEIZE) of thread " << tid
                 << " is not allowed here: " << std::strerror(errno);
  }
  ASSERT_EQ(::ptrace(PTRACE_INTERRUPT, tid, nullptr, nullptr), 0) << std::strerror(errno);
  int wstatus = 0;
  ASSERT_EQ(::waitpid(tid, &wstatus, __WALL), tid) << std::strerror(errno);
  const auto hung_at = Clock::now();

  const double detected = seconds_until(*run.master, "task leases expired", hung_at, 15s);
  EXPECT_GT(detected, 0.0) << run.master->describe();
  EXPECT_LT(detected, 2.0 + 1.5) << "the lease is 2 s: " << run.master->describe();
  std::this_thread::sleep_for(6s - (Clock::now() - hung_at));
  // Its heartbeats went on: it was never declared dead, only its tasks were taken back.
  EXPECT_EQ(run.master->stderr_text().find("declared dead"), std::string::npos)
      << run.master->describe();
  ASSERT_EQ(::ptrace(PTRACE_DETACH, tid, nullptr, nullptr), 0) << std::strerror(errno);

  ASSERT_TRUE(run.master->wait(120s).ok()) << run.master->describe();
  EXPECT_TRUE(victim_->wait(20s).ok()) << victim_->describe();
  EXPECT_TRUE(helper_->wait(20s).ok()) << helper_->describe();
  const std::string err = run.master->stderr_text();
  const auto expired = service_counter(err, "task leases expired").value_or(0);
  EXPECT_GE(expired, 1u) << err;
  EXPECT_GE(service_counter(err, "tasks re-dispatched").value_or(0), expired) << err;
  EXPECT_EQ(service_counter(err, "lost").value_or(99), 0u) << err;
  EXPECT_EQ(service_counter(err, "unusable results").value_or(99), 0u) << err;
  std::cout << "[ measured ] evaluation thread stopped at generation 3 for 6 s; first lease "
               "expiry after "
            << detected << " s (task_lease_s 2), " << expired
            << " leases expired, the worker never declared dead\n";
  expect_same_results(run.expected, run.out);
}

// The master's own computing between generations (SPEA2's selection of population + archive,
// the checkpoint, the outputs) outlasting the heartbeats' liveness costs no worker: the service
// answers heartbeats while it runs (MasterService::while_busy). Population 1500 (archive as
// large) against a liveness of 4 x 0.05 s: before, both workers timed their master out and
// reconnected and the master declared both dead (2 lost, 4 reconnects in 3 generations). (Not
// larger: a sanitized debug build selects many times slower.)
TEST_F(Stalls, WorkersOutliveASelectionLongerThanTheirHeartbeatsLiveness) {
  RunSpec spec;
  spec.seed = 91;
  spec.population = 1500;
  spec.generations = 3;
  spec.local_workers = 2;
  const fs::path file = dir() / "service.textproto";
  write_file(file, "service { heartbeat_interval_s: 0.05 heartbeat_liveness: 4 }\n");
  spec.extra = {"--config", file.string()};
  auto master = run_master("run", spec.args(dir() / "run"), 120s);
  ASSERT_TRUE(master->status().ok()) << master->describe();
  const std::string err = master->stderr_text();
  EXPECT_EQ(service_counter(err, "lost").value_or(99), 0u) << err;
  EXPECT_EQ(err.find("declared dead"), std::string::npos) << err;
  EXPECT_EQ(err.find("not answering; reconnecting"), std::string::npos) << err;
}

class WallTimeLimit : public IntegrationTest {
 protected:
  fs::path limit_config(const std::string& seconds) {
    const fs::path file = dir() / ("limit-" + seconds + ".textproto");
    write_file(file, "max_evaluation_wall_time_s: " + seconds + "\n");
    return file;
  }
};

TEST_F(WallTimeLimit, AnEvaluationPastTheLimitFailsWithTheReasonAndTheWorkerGoesOn) {
  // Every benchmark evaluation sleeps 400 ms against a 0.1 s limit: each is cut off.
  RunSpec spec;
  spec.seed = 71;
  spec.population = 6;
  spec.generations = 2;
  spec.delay_ms = 400;
  spec.local_workers = 1;
  spec.extra = {"--config", limit_config("0.1").string()};
  const fs::path out = dir() / "cut";
  const auto started = Clock::now();
  auto master = run_master("cut", spec.args(out), 60s);
  const double took = std::chrono::duration<double>(Clock::now() - started).count();
  ASSERT_TRUE(master->status().ok()) << master->describe();
  auto rows = parse_csv(read_file(out / "failures.csv"));
  ASSERT_EQ(rows.size(), 1u + 12u) << read_file(out / "failures.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 6u);
    EXPECT_NE(rows[i][4].find("ran past max_evaluation_wall_time_s = 0.1"), std::string::npos)
        << rows[i][4];
    EXPECT_EQ(rows[i][2], "0") << "re-dispatched: the worker stopped serving?";
  }
  // One worker served all 12, each cut at 0.1 s rather than after 0.4 s.
  EXPECT_LT(took, 12 * 0.4) << master->describe();
  std::cout << "[ measured ] 12 evaluations of 400 ms cut at 0.1 s by one worker: run of " << took
            << " s, 12 FAILED rows, none re-dispatched\n";
}

TEST_F(WallTimeLimit, TheLongJumpSimulationIsCutOffBetweenItsSteps) {
  const fs::path out = dir() / "longjump";
  const fs::path config = dir() / "flight.textproto";
  write_file(config, "max_evaluation_wall_time_s: 0.001\nsand { mode: NONE }\n");
  auto master = run_master("longjump",
                           {"--preset", "quick", "--config", config.string(), "--out", out.string(),
                            "--local-workers", "1", "--population", "2", "--generations", "1"},
                           60s);
  ASSERT_TRUE(master->status().ok()) << master->describe();
  auto rows = parse_csv(read_file(out / "failures.csv"));
  ASSERT_EQ(rows.size(), 1u + 2u) << read_file(out / "failures.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_NE(rows[i][4].find("max_evaluation_wall_time_s = 0.001"), std::string::npos)
        << rows[i][4];
    EXPECT_NE(rows[i][4].find("cut off at simulated t = "), std::string::npos) << rows[i][4];
  }
}

TEST_F(WallTimeLimit, AGenerousLimitChangesNoResult) {
  RunSpec reference;
  reference.seed = 72;
  reference.generations = 10;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());
  RunSpec spec = reference;
  spec.delay_ms = 5;
  spec.extra = {"--config", limit_config("30").string()};
  const fs::path out = dir() / "limited";
  auto master = run_master("limited", spec.args(out), 60s);
  ASSERT_TRUE(master->status().ok()) << master->describe();
  expect_same_results(expected, out);
}

TEST_F(WallTimeLimit, ABadLimitIsRefusedNamingTheFieldValueAndRange) {
  expect_master_refused({"--preset", "zdt1", "--config", limit_config("-2").string()},
                        {"max_evaluation_wall_time_s = -2", "0 to 86400"});
}

}  // namespace
}  // namespace longjump::it
