#include <gtest/gtest.h>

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
  EXPECT_TRUE(s.complete("a", 7, 0));
  EXPECT_FALSE(s.complete("a", 7, 0));
  EXPECT_FALSE(s.complete("a", 99, 0));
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
  EXPECT_TRUE(s.complete("a", 5, 0));   // the first attempt's answer arrives first: it wins
  EXPECT_FALSE(s.complete("a", 5, 1));  // the second is a late duplicate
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

}  // namespace
}  // namespace longjump
