#include <gtest/gtest.h>

#include <vector>

#include "master/scheduler.hpp"

namespace longjump {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

SchedulerSettings settings() {
  SchedulerSettings s;
  s.heartbeat_interval = seconds(1);
  s.liveness = 3;
  s.task_lease = seconds(10);
  s.tasks_per_slot = 2;
  return s;
}

const SteadyTime t0{};

// Workers a and b of one slot each, tasks 1 and 2, dispatched at t0.
std::vector<Dispatch> two_workers_two_tasks(Scheduler& s) {
  s.worker_joined("a", "wa", 1, t0);
  s.worker_joined("b", "wb", 1, t0);
  s.add_task(1);
  s.add_task(2);
  return s.dispatch(t0);
}

TEST(Scheduler, FillsEachWorkerUpToSlotsTimesTasksPerSlot) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.worker_joined("b", "wb", 2, t0);
  for (std::uint64_t id = 0; id < 10; ++id) s.add_task(id);
  const auto sent = s.dispatch(t0);
  EXPECT_EQ(sent.size(), 6u);  // 1*2 + 2*2
  std::size_t to_a = 0;
  for (const auto& d : sent) {
    to_a += d.peer == "a";
    EXPECT_EQ(d.attempt, 0u);
  }
  EXPECT_EQ(to_a, 2u);
  EXPECT_EQ(s.queued_tasks(), 4u);
  EXPECT_TRUE(s.dispatch(t0).empty());  // everyone full
}

TEST(Scheduler, FirstResultWinsAndDuplicatesAreLate) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(7);
  ASSERT_EQ(s.dispatch(t0).size(), 1u);
  EXPECT_EQ(s.complete("a", 7, 0, t0), Completion::kCompleted);
  EXPECT_EQ(s.complete("a", 7, 0, t0), Completion::kLate);
  EXPECT_EQ(s.complete("a", 99, 0, t0), Completion::kLate);
  EXPECT_EQ(s.counters().late_results, 2u);
  EXPECT_EQ(s.outstanding_tasks(), 0u);
}

TEST(Scheduler, DeadWorkerTasksAreRedispatchedWithNextAttempt) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(1);
  s.add_task(2);
  ASSERT_EQ(s.dispatch(t0).size(), 2u);
  s.worker_joined("b", "wb", 1, t0 + seconds(2));
  s.heard_from("b", t0 + seconds(3));
  EXPECT_TRUE(s.expire(t0 + milliseconds(2900)).empty());  // a silent 2.9 s: still alive
  const auto dead = s.expire(t0 + milliseconds(3100));
  ASSERT_EQ(dead, std::vector<PeerId>{"a"});
  const auto again = s.dispatch(t0 + milliseconds(3100));
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].task_id, 1u);  // requeued in id order, ahead of new work
  EXPECT_EQ(again[0].attempt, 1u);
  EXPECT_EQ(again[0].peer, "b");
  EXPECT_EQ(s.counters().redispatched, 2u);
  EXPECT_EQ(s.counters().workers_lost, 1u);
}

TEST(Scheduler, ExpiredLeaseIsRedispatchedAndEitherResultCompletes) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(5);
  ASSERT_EQ(s.dispatch(t0).size(), 1u);
  for (int i = 1; i <= 11; ++i) s.heard_from("a", t0 + seconds(i));
  s.expire(t0 + seconds(11));  // the lease of 10 s ran out, the worker is alive
  const auto again = s.dispatch(t0 + seconds(11));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].attempt, 1u);
  EXPECT_EQ(s.complete("a", 5, 0, t0), Completion::kCompleted);  // the first attempt's answer wins
  EXPECT_EQ(s.complete("a", 5, 1, t0), Completion::kLate);       // the second is a late duplicate
}

// A worker that lets a lease run out while it stays alive (heartbeating, but its evaluation not
// returning) does not get that task back while another worker can take it, and the copy it still
// computes counts against its capacity: it fills up instead of being given the next task. When it
// answers at last, its answer completes the task (any attempt's result is the same) and it is
// free again. (Found by review: the requeued task went straight back to it, the tie to the lower
// peer id.)
TEST(Scheduler, AWorkerWhoseLeaseRanOutGetsNeitherThatTaskBackNorMoreWhileItComputesIt) {
  SchedulerSettings one_each = settings();
  one_each.tasks_per_slot = 1;
  Scheduler s(one_each);
  const auto first = two_workers_two_tasks(s);
  ASSERT_EQ(first.size(), 2u);
  ASSERT_EQ(first[0].peer, "a");  // task 1
  EXPECT_EQ(s.complete("b", 2, 0, t0 + seconds(1)), Completion::kCompleted);
  for (int i = 1; i <= 11; ++i) {
    s.heard_from("a", t0 + seconds(i));
    s.heard_from("b", t0 + seconds(i));
  }
  EXPECT_TRUE(s.expire(t0 + seconds(11)).empty());  // a's lease of 10 s ran out; both alive
  const auto again = s.dispatch(t0 + seconds(11));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].peer, "b");
  EXPECT_EQ(again[0].task_id, 1u);
  EXPECT_EQ(again[0].attempt, 1u);
  s.add_task(3);
  EXPECT_TRUE(s.dispatch(t0 + seconds(11)).empty());  // b holds task 1, a still computes it
  EXPECT_EQ(s.complete("a", 1, 0, t0 + seconds(12)), Completion::kCompleted);
  const auto third = s.dispatch(t0 + seconds(12));
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].peer, "a");  // b now computes the losing copy of task 1
  EXPECT_EQ(third[0].task_id, 3u);
}

// A lone worker gets its expired task back, whatever it still holds: nothing else could run it.
TEST(Scheduler, ALoneWorkerGetsItsExpiredTaskBack) {
  SchedulerSettings one_each = settings();
  one_each.tasks_per_slot = 1;
  Scheduler s(one_each);
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(1);
  ASSERT_EQ(s.dispatch(t0).size(), 1u);
  for (int i = 1; i <= 11; ++i) s.heard_from("a", t0 + seconds(i));
  s.expire(t0 + seconds(11));
  const auto again = s.dispatch(t0 + seconds(11));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].peer, "a");
  EXPECT_EQ(again[0].attempt, 1u);
}

// A result for an outstanding task from a peer that was not given that attempt (another peer's
// task, or an attempt never dispatched) does not complete it.
TEST(Scheduler, AResultForATaskOrAttemptNotGivenIsNotTaken) {
  Scheduler s(settings());
  const auto sent = two_workers_two_tasks(s);
  ASSERT_EQ(sent.size(), 2u);
  const PeerId holder = sent[0].peer, other = sent[1].peer;
  EXPECT_EQ(s.complete(other, sent[0].task_id, 0, t0), Completion::kNotGiven);
  EXPECT_EQ(s.complete(holder, sent[0].task_id, 3, t0), Completion::kNotGiven);
  EXPECT_EQ(s.outstanding_tasks(), 2u);
  EXPECT_EQ(s.complete(holder, sent[0].task_id, 0, t0), Completion::kCompleted);
}

// An unusable result: its task goes back to the front of the queue at once and to another
// worker, though the one that sent it has a free slot first in id order.
TEST(Scheduler, ARejectedResultsTaskGoesToAnotherWorkerAtOnce) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.worker_joined("b", "wb", 1, t0);
  s.add_task(1);
  const auto first = s.dispatch(t0);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(first[0].peer, "a");  // least loaded, ties by peer id
  EXPECT_FALSE(s.reject("a", 1));
  const auto again = s.dispatch(t0);  // no lease has run out
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].task_id, 1u);
  EXPECT_EQ(again[0].peer, "b");
  EXPECT_EQ(again[0].attempt, 1u);
  EXPECT_EQ(s.counters().rejected_results, 1u);
  EXPECT_EQ(s.complete("b", 1, 1, t0), Completion::kCompleted);
}

// With no other worker registered, the task goes back to the one that sent the unusable result
// rather than waiting for a worker that may never come.
TEST(Scheduler, ARejectedTaskReturnsToItsWorkerWhenItIsTheOnlyOne) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(1);
  ASSERT_EQ(s.dispatch(t0).size(), 1u);
  s.reject("a", 1);
  const auto again = s.dispatch(t0);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].peer, "a");
}

// At quarantine_after strikes the worker gets nothing more, and its other tasks go elsewhere at
// once; whatever it sends afterwards is not taken.
TEST(Scheduler, AWorkerThatKeepsSendingUnusableResultsIsQuarantined) {
  SchedulerSettings q = settings();
  q.quarantine_after = 2;
  q.tasks_per_slot = 4;
  Scheduler s(q);
  s.worker_joined("a", "wa", 1, t0);
  for (std::uint64_t t = 1; t <= 4; ++t) s.add_task(t);
  ASSERT_EQ(s.dispatch(t0).size(), 4u);  // all four to "a"
  EXPECT_FALSE(s.reject("a", 1));
  EXPECT_TRUE(s.reject("a", 2));
  EXPECT_TRUE(s.quarantined("a"));
  EXPECT_EQ(s.counters().workers_quarantined, 1u);
  EXPECT_TRUE(s.dispatch(t0).empty());  // nobody left to take them
  EXPECT_EQ(s.complete("a", 3, 0, t0), Completion::kLate);
  s.worker_joined("b", "wb", 1, t0);
  const auto moved = s.dispatch(t0);
  ASSERT_EQ(moved.size(), 4u);  // all four, at once, none waiting for a lease
  for (const auto& d : moved) EXPECT_EQ(d.peer, "b");
  EXPECT_EQ(s.total_slots(), 1u);  // the quarantined worker's slot does not count
}

// A quarantined worker that says it is stopping, with nothing running, and then Hello again on
// the same connection is the same untrusted worker: it gets no task (before, the Hello
// registered it afresh, with no strikes).
TEST(Scheduler, AQuarantinedWorkerCannotComeBackByStoppingAndSayingHelloAgain) {
  SchedulerSettings q = settings();
  q.quarantine_after = 1;
  Scheduler s(q);
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(1);
  ASSERT_EQ(s.dispatch(t0).size(), 1u);
  ASSERT_TRUE(s.reject("a", 1));
  EXPECT_FALSE(s.worker_stopping("a", 0).forgotten);
  s.worker_joined("a", "wa", 1, t0 + seconds(1));
  EXPECT_TRUE(s.quarantined("a"));
  EXPECT_TRUE(s.dispatch(t0 + seconds(1)).empty());
  EXPECT_EQ(s.counters().workers_joined, 1u);
  // A healthy worker that stops is forgotten, and may join again.
  s.worker_joined("b", "wb", 1, t0 + seconds(1));
  EXPECT_TRUE(s.worker_stopping("b", 0).forgotten);
  s.worker_joined("b", "wb", 1, t0 + seconds(2));
  ASSERT_EQ(s.dispatch(t0 + seconds(2)).size(), 1u);
}

TEST(Scheduler, HeartbeatsDueOncePerInterval) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  EXPECT_TRUE(s.heartbeats_due(t0 + milliseconds(500)).empty());
  EXPECT_EQ(s.heartbeats_due(t0 + seconds(1)).size(), 1u);
  EXPECT_TRUE(s.heartbeats_due(t0 + milliseconds(1500)).empty());
  EXPECT_LE(s.next_deadline(), t0 + seconds(2));
}

TEST(Scheduler, UnknownPeerIsNotHeard) {
  Scheduler s(settings());
  EXPECT_FALSE(s.heard_from("ghost", t0));
  EXPECT_FALSE(s.is_registered("ghost"));
}

TEST(Scheduler, CancelAllForgetsTheBatch) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  s.add_task(1);
  s.add_task(2);
  s.add_task(3);
  s.dispatch(t0);
  s.cancel_all();
  EXPECT_EQ(s.outstanding_tasks(), 0u);
  EXPECT_EQ(s.queued_tasks(), 0u);
  s.add_task(4);
  EXPECT_EQ(s.dispatch(t0).size(), 1u);  // capacity was released
}

// Two workers of one slot, one task each: "a" answers task 1 in 100 ms and task 3 in 50 ms
// (median 100 ms), "b" sits on task 2. Returns the scheduler at t0 + 150 ms, task 2 alone in
// flight.
Scheduler straggling_run(SchedulerSettings settings_used) {
  settings_used.tasks_per_slot = 1;
  Scheduler s(settings_used);
  s.worker_joined("a", "wa", 1, t0);
  s.worker_joined("b", "wb", 1, t0);
  for (std::uint64_t id = 1; id <= 3; ++id) s.add_task(id);
  const auto first = s.dispatch(t0);
  EXPECT_EQ(first.size(), 2u);
  EXPECT_EQ(s.complete("a", 1, 0, t0 + milliseconds(100)), Completion::kCompleted);
  const auto third = s.dispatch(t0 + milliseconds(100));
  EXPECT_EQ(third.size(), 1u);
  EXPECT_EQ(s.complete("a", 3, 0, t0 + milliseconds(150)), Completion::kCompleted);
  return s;
}

// With nothing queued, a task in flight twice the median latency goes to the free worker too,
// as another attempt; the first answer wins and the other copy's is late, not unusable.
TEST(Scheduler, AStragglerIsBackedUpToAFreeWorkerAndTheFirstResultWins) {
  Scheduler s = straggling_run(settings());
  EXPECT_TRUE(s.dispatch(t0 + milliseconds(150)).empty());  // 150 ms < 2 x 100 ms
  EXPECT_EQ(s.next_deadline(), t0 + milliseconds(200));     // when it turns straggler
  const auto backup = s.dispatch(t0 + milliseconds(200));
  ASSERT_EQ(backup.size(), 1u);
  EXPECT_EQ(backup[0].peer, "a");
  EXPECT_EQ(backup[0].task_id, 2u);
  EXPECT_EQ(backup[0].attempt, 1u);
  EXPECT_TRUE(backup[0].backup);
  EXPECT_EQ(s.counters().backups, 1u);
  EXPECT_EQ(s.counters().redispatched, 0u);  // a backup is not a re-dispatch
  EXPECT_EQ(s.in_flight_tasks(), 1u);        // one task, two copies
  EXPECT_TRUE(s.dispatch(t0 + seconds(5)).empty()) << "one backup per task at a time";

  EXPECT_EQ(s.complete("a", 2, 1, t0 + milliseconds(300)), Completion::kCompleted);
  EXPECT_EQ(s.complete("b", 2, 0, t0 + milliseconds(400)), Completion::kLate);
  EXPECT_EQ(s.counters().late_results, 1u);
  EXPECT_EQ(s.counters().rejected_results, 0u);
  EXPECT_FALSE(s.quarantined("b"));
  EXPECT_EQ(s.outstanding_tasks(), 0u);
  s.add_task(4);
  s.add_task(5);
  EXPECT_EQ(s.dispatch(t0 + milliseconds(400)).size(), 2u) << "both copies' slots are free";
}

// The original copy may answer first; a copy whose lease ends leaves the other to answer, and a
// task is queued again only when no copy of it is left.
TEST(Scheduler, ABackedUpTaskIsRequeuedOnlyWhenNoCopyIsLeft) {
  Scheduler s = straggling_run(settings());
  ASSERT_EQ(s.dispatch(t0 + milliseconds(200)).size(), 1u);
  // b's lease (10 s from t0) ends; a's copy (from 200 ms) is still running.
  for (int i = 1; i <= 10; ++i) {
    s.heard_from("a", t0 + seconds(i));
    s.heard_from("b", t0 + seconds(i));
  }
  s.expire(t0 + seconds(10));
  EXPECT_EQ(s.queued_tasks(), 0u);
  EXPECT_EQ(s.in_flight_tasks(), 1u);
  // a dies: no copy left, the task waits in the queue for b (attempt 2).
  s.heard_from("b", t0 + seconds(14));
  ASSERT_EQ(s.expire(t0 + seconds(14)), std::vector<PeerId>{"a"});
  const auto again = s.dispatch(t0 + seconds(14));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].peer, "b");
  EXPECT_EQ(again[0].attempt, 2u);
  EXPECT_FALSE(again[0].backup);
  // b's first answer (attempt 0, its lease long over) still completes the task.
  EXPECT_EQ(s.complete("b", 2, 0, t0 + seconds(15)), Completion::kCompleted);
  EXPECT_EQ(s.complete("b", 2, 2, t0 + seconds(15)), Completion::kLate);
}

// `sent` is exactly one backup, of `task_id` to `peer`.
void expect_one_backup(const std::vector<Dispatch>& sent, const PeerId& peer,
                       std::uint64_t task_id) {
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].peer, peer);
  EXPECT_EQ(sent[0].task_id, task_id);
  EXPECT_TRUE(sent[0].backup);
}

// With 2 tasks per slot a worker holding one task still has room, but no idle slot: a backup
// sent there would wait behind its own task. It gets the backup once its slot is idle.
TEST(Scheduler, ABackupGoesOnlyToAWorkerWithAnIdleSlot) {
  Scheduler s(settings());  // 2 tasks per slot
  s.worker_joined("a", "wa", 1, t0);
  s.worker_joined("b", "wb", 1, t0);
  for (std::uint64_t id = 1; id <= 4; ++id) s.add_task(id);
  const auto sent = s.dispatch(t0);
  ASSERT_EQ(sent.size(), 4u);  // a: 1 and 3, b: 2 and 4
  EXPECT_EQ(s.complete("a", 1, 0, t0 + milliseconds(100)), Completion::kCompleted);
  EXPECT_EQ(s.complete("b", 2, 0, t0 + milliseconds(100)), Completion::kCompleted);
  // Tasks 3 and 4 are past twice the 100 ms median, nothing is queued, each worker has room for
  // one more task but no idle slot.
  EXPECT_TRUE(s.dispatch(t0 + milliseconds(300)).empty());
  EXPECT_EQ(s.counters().backups, 0u);
  EXPECT_EQ(s.complete("a", 3, 0, t0 + milliseconds(350)), Completion::kCompleted);
  expect_one_backup(s.dispatch(t0 + milliseconds(350)), "a", 4);
}

// The loser of a backup race goes on computing its copy: its worker is not idle until it
// answers, so the next straggler's backup waits for it rather than queueing behind that copy.
TEST(Scheduler, AWorkerStillComputingALosingCopyGetsNoBackupUntilItAnswers) {
  Scheduler s = straggling_run(settings());
  ASSERT_EQ(s.dispatch(t0 + milliseconds(200)).size(), 1u);  // task 2's backup to a
  EXPECT_EQ(s.complete("a", 2, 1, t0 + milliseconds(300)), Completion::kCompleted);
  s.add_task(4);
  const auto fourth = s.dispatch(t0 + milliseconds(300));
  ASSERT_EQ(fourth.size(), 1u);
  EXPECT_EQ(fourth[0].peer, "a");  // a and b both look free; the tie goes to a
  // Task 4 turns straggler at 500 ms; b still computes its losing copy of task 2.
  EXPECT_TRUE(s.dispatch(t0 + milliseconds(500)).empty());
  EXPECT_EQ(s.complete("b", 2, 0, t0 + milliseconds(600)), Completion::kLate);
  expect_one_backup(s.dispatch(t0 + milliseconds(600)), "b", 4);
}

// Three workers of one slot: c's result for task 3 was unusable, so task 3 waits for a or b,
// both busy, while c is idle. b's task 2 turns straggler: c backs it up, though the queue still
// holds task 3 (which c must not take).
TEST(Scheduler, AnIdleWorkerBacksUpAStragglerWhileTheQueueHoldsOnlyATaskItMustNotTake) {
  SchedulerSettings one = settings();
  one.tasks_per_slot = 1;
  Scheduler s(one);
  for (const char* peer : {"a", "b", "c"}) s.worker_joined(peer, std::string("w") + peer, 1, t0);
  for (std::uint64_t id = 1; id <= 4; ++id) s.add_task(id);
  ASSERT_EQ(s.dispatch(t0).size(), 3u);  // a: 1, b: 2, c: 3; 4 queued
  EXPECT_EQ(s.complete("a", 1, 0, t0 + milliseconds(100)), Completion::kCompleted);  // median
  const auto fourth = s.dispatch(t0 + milliseconds(100));
  ASSERT_EQ(fourth.size(), 1u);
  EXPECT_EQ(fourth[0].peer, "a");
  EXPECT_FALSE(s.reject("c", 3));
  EXPECT_TRUE(s.dispatch(t0 + milliseconds(120)).empty());  // task 3 waits for a or b
  EXPECT_EQ(s.queued_tasks(), 1u);
  // Task 2 (sent at t0) is past twice the 100 ms median at 250 ms; task 4 (100 ms) is not.
  expect_one_backup(s.dispatch(t0 + milliseconds(250)), "c", 2);
  EXPECT_EQ(s.queued_tasks(), 1u);
  // b answers its task 2 first; then task 3 goes to b, not to c.
  EXPECT_EQ(s.complete("b", 2, 0, t0 + milliseconds(260)), Completion::kCompleted);
  const auto third = s.dispatch(t0 + milliseconds(260));
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].peer, "b");
  EXPECT_EQ(third[0].task_id, 3u);
}

// No backup while tasks wait in the queue for a free slot, to the worker holding the task, to a
// worker whose result for it was unusable, or with backup_after = 0.
TEST(Scheduler, NoBackupWhileTasksWaitOrWithoutAnotherWorkerOrWhenOff) {
  SchedulerSettings off = settings();
  off.backup_after = 0;
  Scheduler disabled = straggling_run(off);
  EXPECT_TRUE(disabled.dispatch(t0 + seconds(5)).empty());
  EXPECT_EQ(disabled.next_deadline(), t0 + seconds(1));  // the heartbeats only

  Scheduler s = straggling_run(settings());
  s.add_task(4);  // queued behind nothing: it goes to a, whose slot is then full
  const auto sent = s.dispatch(t0 + seconds(1));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_FALSE(sent[0].backup);
  s.add_task(5);  // now waits: every slot is taken
  EXPECT_TRUE(s.dispatch(t0 + seconds(2)).empty());
  EXPECT_EQ(s.counters().backups, 0u);

  Scheduler avoided = straggling_run(settings());
  avoided.reject("a", 2);  // a's (unasked) answer for task 2 was unusable: a is avoided for it
  EXPECT_TRUE(avoided.dispatch(t0 + seconds(1)).empty());
  EXPECT_EQ(avoided.counters().backups, 0u);
}

// A worker that says it is stopping gets no more tasks; the tasks it held go to others at once,
// while the result of the one it still computes counts (the first copy to answer wins); once it
// says none is still running it is forgotten, not counted as lost.
TEST(Scheduler, AStoppingWorkersTasksGoToOthersItsRunningResultCountsAndItIsForgotten) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  for (std::uint64_t id = 1; id <= 3; ++id) s.add_task(id);
  ASSERT_EQ(s.dispatch(t0).size(), 2u);  // tasks 1 and 2 at a (1 slot, 2 a slot)
  const Scheduler::Stopping said = s.worker_stopping("a", 1);  // runs 1, dropped 2
  EXPECT_TRUE(said.first);
  EXPECT_EQ(said.tasks, 2u);
  EXPECT_FALSE(said.forgotten);
  EXPECT_EQ(s.workers_taking_tasks(), 0u);
  EXPECT_EQ(s.queued_tasks(), 3u);
  EXPECT_TRUE(s.dispatch(t0).empty()) << "a stopping worker was given a task";

  s.worker_joined("b", "wb", 1, t0);
  const auto to_b = s.dispatch(t0);
  ASSERT_EQ(to_b.size(), 2u);
  EXPECT_EQ(to_b[0].task_id, 1u);  // a's tasks first, in order
  EXPECT_EQ(to_b[1].task_id, 2u);
  EXPECT_EQ(s.workers_taking_tasks(), 1u);
  // a finishes task 1 before b: its result completes it, b's copy is late.
  EXPECT_EQ(s.complete("a", 1, 0, t0 + seconds(1)), Completion::kCompleted);
  EXPECT_EQ(s.complete("b", 1, to_b[0].attempt, t0 + seconds(2)), Completion::kLate);
  EXPECT_FALSE(s.worker_stopping("a", 1).first);
  EXPECT_TRUE(s.is_registered("a")) << "forgotten while it said one was still running";
  EXPECT_TRUE(s.worker_stopping("a", 0).forgotten);
  EXPECT_FALSE(s.is_registered("a"));
  EXPECT_EQ(s.complete("b", 2, to_b[1].attempt, t0 + seconds(2)), Completion::kCompleted);
  EXPECT_EQ(s.outstanding_tasks(), 1u);  // task 3, for b
  EXPECT_EQ(s.counters().workers_lost, 0u);
}

TEST(Scheduler, AStoppingWorkerThatRunsNothingIsForgottenAtOnce) {
  Scheduler s(settings());
  s.worker_joined("a", "wa", 1, t0);
  const Scheduler::Stopping said = s.worker_stopping("a", 0);
  EXPECT_TRUE(said.first);
  EXPECT_EQ(said.tasks, 0u);
  EXPECT_TRUE(said.forgotten);
  EXPECT_FALSE(s.is_registered("a"));
  EXPECT_EQ(s.counters().workers_lost, 0u);
}

}  // namespace
}  // namespace longjump
