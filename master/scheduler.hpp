// The master's bookkeeping of workers and tasks, as a pure state machine: every method takes the
// current time and returns what to send, so it is tested without sockets or sleeps.
//
// Workers register with Hello and stay alive while they are heard from: any message counts, and
// one silent for `liveness` heartbeat intervals is dead. A worker is given up to
// slots x tasks_per_slot tasks at once (several in flight per slot hide the round trip). Every
// dispatch has a lease; when the lease expires or the worker dies the task goes back to the
// front of the queue with attempt + 1. The first valid result for an outstanding task completes
// it, whichever attempt or worker it comes from; later ones are counted and dropped.
//
// Stragglers: once no task is queued (a generation's last tasks are in flight) and a worker has an
// idle slot (fewer tasks than slots: queued work at a worker is not idleness), a task in flight
// longer than `backup_after` times the typical latency (the median dispatch-to-result time of the
// last results) is also sent to that worker: a backup, another attempt of the same task, at most
// one per task at a time. Evaluations are deterministic, so whichever copy answers first completes
// the task with the same result; the other's answer is a late result, dropped like any duplicate
// (no strike). There is no way to stop the losing copy, so backups wait for a real straggler (a
// slow, frozen or dead worker) instead of doubling every generation's tail.
//
// A result the master cannot use (reject(): a non-finite objective, a wrong objective count, a
// task or attempt the worker was never given) is dropped: the task goes back to the front of the
// queue at once, not to be given to that worker again while another can take it, and the worker
// gets a strike. At `quarantine_after` strikes it is quarantined: still registered and answered,
// never given a task again. So a broken or hostile worker neither stops the run nor stalls it,
// and the results are those a healthy worker computes.
//
// Must never: do I/O, read the clock itself, or decide anything from arrival order that could
// reach the results (results are keyed by task id).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace longjump {

using SteadyTime = std::chrono::steady_clock::time_point;
using PeerId = std::string;  // the ROUTER routing id of a worker's connection

struct SchedulerSettings {
  std::chrono::duration<double> heartbeat_interval{1.0};
  unsigned liveness = 3;
  std::chrono::duration<double> task_lease{600.0};
  unsigned tasks_per_slot = 2;
  unsigned quarantine_after = 3;  // unusable results from one worker
  // A task in flight this many times the median latency is backed up to a free worker when no
  // task is queued; 0: never (service.backup_after).
  double backup_after = 2.0;
};

struct Dispatch {
  PeerId peer;
  std::uint64_t task_id = 0;
  std::uint32_t attempt = 0;
  bool backup = false;  // a copy of a task still in flight elsewhere
};

struct SchedulerCounters {
  std::uint64_t redispatched = 0;    // attempts beyond the first
  std::uint64_t late_results = 0;    // results for tasks already done, or unknown
  std::uint64_t leases_expired = 0;  // copies taken back from a worker that still answers
  std::uint64_t workers_joined = 0;
  std::uint64_t workers_lost = 0;
  std::uint64_t rejected_results = 0;  // unusable: dropped, their tasks re-dispatched at once
  std::uint64_t workers_quarantined = 0;
  std::uint64_t backups = 0;  // backup copies of straggling tasks sent (not in redispatched)
};

/// What a result's (peer, task, attempt) is to the scheduler.
enum class Completion {
  kCompleted,  // it completes an outstanding task: keep it
  kLate,       // the task is done already, or unknown: drop it
  kNotGiven,   // the task is outstanding but this peer was never given this attempt: reject it
};

class Scheduler {
 public:
  explicit Scheduler(SchedulerSettings settings) : settings_(settings) {}

  /// A Hello: registers (or re-registers) the peer with its slots.
  void worker_joined(const PeerId& peer, std::string worker_id, unsigned slots, SteadyTime now);
  /// Any message from a registered peer keeps it alive. Returns false if the peer is unknown.
  bool heard_from(const PeerId& peer, SteadyTime now);
  bool is_registered(const PeerId& peer) const { return workers_.count(peer) != 0; }
  /// A stopping worker (Heartbeat.stopping): it gets no more tasks, and its tasks go back to the
  /// front of the queue for others, while the results of the copies it still computes count
  /// (whichever copy answers first completes a task). Once it says none is `still_running` it is
  /// forgotten, not counted as lost; unless it is quarantined, which it stays, given nothing,
  /// until it goes silent (a Hello on the same connection must not make it trusted again).
  struct Stopping {
    bool first = false;      // the first time it said so
    std::size_t tasks = 0;   // the tasks it held then, now queued for others
    bool forgotten = false;  // it holds nothing: no longer registered
  };
  Stopping worker_stopping(const PeerId& peer, std::uint32_t still_running);
  /// The worker_id the peer said Hello with; empty if the peer is unknown.
  std::string worker_id(const PeerId& peer) const;

  /// Queues a new task (attempt 0 on first dispatch).
  void add_task(std::uint64_t task_id);
  /// A result arrived (of a usable form: the caller checks its objectives first). A completed
  /// task frees its slot at every worker holding a copy of it.
  Completion complete(const PeerId& peer, std::uint64_t task_id, std::uint32_t attempt,
                      SteadyTime now);
  /// A result from `peer` the caller cannot use: dropped, its task (if the peer holds it) back at
  /// the front of the queue, the peer struck. Returns true if this strike quarantined it.
  bool reject(const PeerId& peer, std::uint64_t task_id);
  bool quarantined(const PeerId& peer) const;

  /// Assigns queued tasks to workers with free capacity, least-loaded first, ties by peer id;
  /// with none queued, backs up straggling tasks (oldest first, ties by task id).
  std::vector<Dispatch> dispatch(SteadyTime now);
  /// Removes dead workers (returned) and requeues their tasks; requeues tasks whose lease ran out.
  std::vector<PeerId> expire(SteadyTime now);
  /// Peers due a heartbeat from the master (marks them sent).
  std::vector<PeerId> heartbeats_due(SteadyTime now);

  /// Forgets every outstanding task (an interrupted batch); their late results count as late.
  void cancel_all();
  /// Registered peers, in id order.
  std::vector<PeerId> peers() const;

  std::size_t outstanding_tasks() const { return outstanding_.size(); }
  /// Outstanding tasks at a worker now (the others wait in the queue).
  std::size_t in_flight_tasks() const;
  /// Registered workers that are quarantined.
  std::size_t quarantined_workers() const;
  /// Registered workers that can be given a task: neither quarantined nor stopping.
  std::size_t workers_taking_tasks() const;
  std::size_t queued_tasks() const { return queue_.size(); }
  std::size_t worker_count() const { return workers_.size(); }
  std::size_t total_slots() const;
  /// Earliest time at which expire(), heartbeats_due() or a backup may have something to do.
  SteadyTime next_deadline() const;
  const SchedulerCounters& counters() const { return counters_; }

 private:
  struct Worker {
    std::string worker_id;
    unsigned slots = 1;
    SteadyTime last_heard;
    SteadyTime last_heartbeat_sent;
    std::set<std::uint64_t> in_flight;  // task ids
    unsigned strikes = 0;               // unusable results
    bool stopping = false;              // said so in a heartbeat: no new tasks
    // (task, attempt) copies taken off this worker while it presumably still computes them: the
    // loser of a backup race, a copy whose lease ran out. Until it answers them (or dies) it is
    // not idle enough for a backup, whatever in_flight says.
    std::set<std::pair<std::uint64_t, std::uint32_t>> abandoned;
  };
  struct Copy {  // one attempt of a task at a worker
    std::uint32_t attempt = 0;
    SteadyTime sent;
    SteadyTime lease_end;
  };
  struct Task {
    std::uint32_t next_attempt = 0;
    std::map<PeerId, Copy> at;              // where it is in flight: at most one backup besides
    std::map<std::uint32_t, PeerId> given;  // attempt -> the peer it was dispatched to
    std::set<PeerId> avoid;  // peers whose result for it was unusable, or whose lease ran out
  };

  /// Takes the copy of `task_id` off `peer` (its slot freed); a task left with no copy goes
  /// back to the front of the queue.
  void drop_copy(std::uint64_t task_id, Task& task, const PeerId& peer);
  std::chrono::steady_clock::duration interval() const;
  /// The time in flight after which a lone copy is a straggler, if results give a typical
  /// latency and backups are on.
  std::optional<std::chrono::steady_clock::duration> backup_threshold() const;
  /// The least loaded worker that could take a backup of `task` now (a slot idle, not
  /// quarantined, not holding it, not avoided for it), ties by peer id; nullptr if none.
  const PeerId* backup_peer(const Task& task) const;
  void backup_stragglers(SteadyTime now, std::vector<Dispatch>& out);

  SchedulerSettings settings_;
  std::map<PeerId, Worker> workers_;
  std::map<std::uint64_t, Task> outstanding_;
  std::deque<std::uint64_t> queue_;
  SchedulerCounters counters_;
  // Dispatch-to-result times of the last results (any batch), for the backup threshold.
  std::deque<std::chrono::steady_clock::duration> recent_latencies_;
};

}  // namespace longjump
