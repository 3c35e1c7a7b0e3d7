// docs/design.md §5, master/scheduler.hpp "Stragglers": a worker frozen (SIGSTOP) while it holds
// tasks stalls nothing: once the rest of the generation is done, its tasks are backed up to the
// free worker, whose answers complete them, long before the lease (600 s) or the liveness (30 s
// here) would hand them on. The frozen worker, resumed (SIGCONT), answers late: dropped, not
// counted unusable, nobody quarantined or lost. The archive is the undisturbed run's and
// history.csv counts the backups.
#include <signal.h>

#include <iostream>
#include <thread>

#include "tests/integration/harness.hpp"

namespace longjump::it {
namespace {

using Stragglers = IntegrationTest;
using Clock = std::chrono::steady_clock;

TEST_F(Stragglers, AFrozenWorkersTasksAreBackedUpAndTheRunGoesOnAtFullPace) {
  RunSpec spec;
  spec.seed = 83;
  spec.generations = 14;
  spec.delay_ms = 50;
  spec.local_workers = 0;
  // A frozen worker sends no heartbeats: with the default liveness (3 s) it would be declared
  // dead and its tasks re-dispatched anyway. 30 s leaves the backups alone to keep the run going.
  write_file(dir() / "service.textproto", "service { heartbeat_liveness: 30 }\n");
  spec.extra = {"--config", (dir() / "service.textproto").string()};
  RunSpec reference = spec;
  reference.delay_ms = 0;
  reference.local_workers = 2;
  DisturbedRun run = start_disturbed_run(spec, reference);
  ASSERT_FALSE(HasFailure());
  auto fast = start_remote_worker("fast", run.endpoint);
  auto frozen = start_remote_worker("frozen", run.endpoint);
  Process& master = *run.master;

  constexpr unsigned kFreezeAt = 3, kThawAt = 8;
  ASSERT_TRUE(wait_for_generation(master, kFreezeAt)) << master.describe();
  // Mid-generation: each worker holds the 2 tasks (1 slot x tasks_per_slot) it was given.
  std::this_thread::sleep_for(30ms);
  frozen->signal(SIGSTOP);
  const auto frozen_at = Clock::now();
  const unsigned from = last_generation(master.stdout_text());
  const bool reached = wait_for_generation(master, kThawAt, 25s);
  const double frozen_s = std::chrono::duration<double>(Clock::now() - frozen_at).count();
  const unsigned to = last_generation(master.stdout_text());
  frozen->signal(SIGCONT);
  ASSERT_TRUE(reached) << "the run stalled behind the frozen worker: " << master.describe();
  // Without backups each of these generations would wait 30 s for the liveness.
  const double per_generation = frozen_s / (to - from);
  std::cout << "[stragglers] " << to - from << " generations with a frozen worker in " << frozen_s
            << " s (" << per_generation << " s each; liveness 30 s, lease 600 s)\n";
  EXPECT_LT(per_generation, 5.0) << master.describe();

  const ExitStatus status = master.wait(60s);
  ASSERT_TRUE(status.ok()) << master.describe();
  const std::string err = master.stderr_text();
  const auto backups = service_counter(err, "task backups");
  ASSERT_TRUE(backups.has_value()) << err;
  // The tasks it held when it froze. Those copies then count against its capacity (it still
  // computes them, as far as the master knows), so it is given nothing of the later generations
  // while frozen: before 2026-12-24 it was given two tasks a generation, each backed up in turn.
  EXPECT_GE(*backups, 1u) << err;
  const std::string history = read_file(run.out / "history.csv");
  EXPECT_EQ(last_row_field(history, "backups"), std::to_string(*backups)) << history;
  EXPECT_EQ(service_counter(err, "lost").value_or(1), 0u) << err;
  EXPECT_EQ(service_counter(err, "unusable results").value_or(1), 0u) << err;
  EXPECT_EQ(service_counter(err, "workers quarantined").value_or(1), 0u) << err;
  EXPECT_GE(service_counter(err, "late results").value_or(0), 1u)
      << "the thawed worker's answers should have come late: " << err;
  std::cout << "[stragglers] " << *backups << " task backups, "
            << service_counter(err, "late results").value_or(0)
            << " late results dropped, 0 unusable, 0 lost\n";
  expect_same_results(run.expected, run.out);
}

}  // namespace
}  // namespace longjump::it
