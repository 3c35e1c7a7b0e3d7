#include "master/scheduler.hpp"

#include <algorithm>
#include <limits>

namespace longjump {
namespace {

// Results whose latency sets the typical one: enough for a stable median, few enough to follow a
// change of pace (another problem, workers joining).
constexpr std::size_t kLatencyWindow = 32;

}  // namespace

std::chrono::steady_clock::duration Scheduler::interval() const {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      settings_.heartbeat_interval);
}

void Scheduler::worker_joined(const PeerId& peer, std::string worker_id, unsigned slots,
                              SteadyTime now) {
  auto [it, inserted] = workers_.try_emplace(peer);
  if (inserted) ++counters_.workers_joined;
  it->second.worker_id = std::move(worker_id);
  it->second.slots = std::max(1u, slots);
  it->second.last_heard = now;
  it->second.last_heartbeat_sent = now;
}

bool Scheduler::heard_from(const PeerId& peer, SteadyTime now) {
  const auto it = workers_.find(peer);
  if (it == workers_.end()) return false;
  it->second.last_heard = now;
  return true;
}

Scheduler::Stopping Scheduler::worker_stopping(const PeerId& peer, std::uint32_t still_running) {
  Stopping said;
  const auto w = workers_.find(peer);
  if (w == workers_.end()) return said;
  Worker& worker = w->second;
  if (!worker.stopping) {
    worker.stopping = true;
    said.first = true;
    said.tasks = worker.in_flight.size();
    // Requeued in descending id order, so that the queue front holds them in ascending order.
    const std::set<std::uint64_t> held = worker.in_flight;
    for (auto t = held.rbegin(); t != held.rend(); ++t) {
      const auto task = outstanding_.find(*t);
      if (task == outstanding_.end() || task->second.at.count(peer) == 0) continue;
      worker.abandoned.insert({*t, task->second.at.at(peer).attempt});
      drop_copy(*t, task->second, peer);
    }
  }
  // A quarantined worker is not forgotten: on the same connection a Hello would register it
  // again with no strikes, and it would get tasks. It stays, given nothing, until it goes silent.
  if (still_running == 0 && worker.strikes < settings_.quarantine_after) {
    workers_.erase(w);
    said.forgotten = true;
  }
  return said;
}

std::size_t Scheduler::workers_taking_tasks() const {
  std::size_t n = 0;
  for (const auto& [peer, w] : workers_) n += w.strikes < settings_.quarantine_after && !w.stopping;
  return n;
}

std::string Scheduler::worker_id(const PeerId& peer) const {
  const auto it = workers_.find(peer);
  return it == workers_.end() ? std::string() : it->second.worker_id;
}

void Scheduler::add_task(std::uint64_t task_id) {
  if (!outstanding_.try_emplace(task_id).second) return;
  queue_.push_back(task_id);
}

Completion Scheduler::complete(const PeerId& peer, std::uint64_t task_id, std::uint32_t attempt,
                               SteadyTime now) {
  if (const auto w = workers_.find(peer); w != workers_.end())
    w->second.abandoned.erase({task_id, attempt});  // it is done with that copy
  const auto it = outstanding_.find(task_id);
  if (it == outstanding_.end()) {
    ++counters_.late_results;
    const auto w = workers_.find(peer);
    if (w != workers_.end()) w->second.in_flight.erase(task_id);
    return Completion::kLate;
  }
  // Any attempt's result is the same pure function of (config, genome), but only from the peer
  // that attempt was given to: anything else is a peer answering what it was never asked.
  if (quarantined(peer)) {
    ++counters_.late_results;  // whatever it sends now is not trusted
    return Completion::kLate;
  }
  const auto given = it->second.given.find(attempt);
  if (given == it->second.given.end() || given->second != peer) return Completion::kNotGiven;
  const auto copy = it->second.at.find(peer);
  if (copy != it->second.at.end() && copy->second.attempt == attempt) {
    recent_latencies_.push_back(now - copy->second.sent);
    if (recent_latencies_.size() > kLatencyWindow) recent_latencies_.pop_front();
  }
  // Every copy's slot is free now: the losing copy's answer, when it comes, is late.
  for (const auto& [holder, held] : it->second.at) {
    const auto w = workers_.find(holder);
    if (w == workers_.end()) continue;
    w->second.in_flight.erase(task_id);
    if (holder != peer || held.attempt != attempt)
      w->second.abandoned.insert({task_id, held.attempt});
  }
  outstanding_.erase(it);
  // It may still be queued after a lease expiry or a worker loss; skipping it there is cheaper
  // than a search now.
  return Completion::kCompleted;
}

bool Scheduler::reject(const PeerId& peer, std::uint64_t task_id) {
  ++counters_.rejected_results;
  const auto task = outstanding_.find(task_id);
  if (const auto w = workers_.find(peer); w != workers_.end()) {
    // Whichever attempt it answered, it is done with this task's copies.
    auto& abandoned = w->second.abandoned;
    abandoned.erase(abandoned.lower_bound({task_id, 0}),
                    abandoned.upper_bound({task_id, std::numeric_limits<std::uint32_t>::max()}));
  }
  if (task != outstanding_.end()) {
    task->second.avoid.insert(peer);
    // A copy still in flight elsewhere (a backup) is left to answer.
    if (task->second.at.count(peer) != 0) drop_copy(task_id, task->second, peer);
  }
  const auto w = workers_.find(peer);
  if (w == workers_.end() || w->second.strikes >= settings_.quarantine_after) return false;
  if (++w->second.strikes < settings_.quarantine_after) return false;
  ++counters_.workers_quarantined;
  // Its other tasks go elsewhere at once rather than at their leases' end.
  const std::set<std::uint64_t> held = w->second.in_flight;
  for (auto t = held.rbegin(); t != held.rend(); ++t) {
    const auto other = outstanding_.find(*t);
    if (other != outstanding_.end() && other->second.at.count(peer) != 0)
      drop_copy(*t, other->second, peer);
  }
  w->second.in_flight.clear();
  return true;
}

bool Scheduler::quarantined(const PeerId& peer) const {
  const auto w = workers_.find(peer);
  return w != workers_.end() && w->second.strikes >= settings_.quarantine_after;
}

void Scheduler::cancel_all() {
  outstanding_.clear();
  queue_.clear();
  for (auto& [_, w] : workers_) w.in_flight.clear();
}

std::vector<PeerId> Scheduler::peers() const {
  std::vector<PeerId> all;
  for (const auto& [peer, _] : workers_) all.push_back(peer);
  return all;
}

std::size_t Scheduler::in_flight_tasks() const {
  return static_cast<std::size_t>(
      std::count_if(outstanding_.begin(), outstanding_.end(),
                    [](const auto& t) { return !t.second.at.empty(); }));
}

std::size_t Scheduler::quarantined_workers() const {
  return static_cast<std::size_t>(
      std::count_if(workers_.begin(), workers_.end(),
                    [&](const auto& w) { return w.second.strikes >= settings_.quarantine_after; }));
}

std::size_t Scheduler::total_slots() const {
  std::size_t slots = 0;
  for (const auto& [_, w] : workers_)
    if (w.strikes < settings_.quarantine_after) slots += w.slots;
  return slots;
}

std::vector<Dispatch> Scheduler::dispatch(SteadyTime now) {
  std::vector<Dispatch> out;
  const auto lease =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(settings_.task_lease);
  std::deque<std::uint64_t> waiting;  // tasks only avoided workers could take now, in order
  while (!queue_.empty()) {
    const std::uint64_t task_id = queue_.front();
    const auto task_it = outstanding_.find(task_id);
    if (task_it == outstanding_.end() || !task_it->second.at.empty()) {
      queue_.pop_front();  // completed meanwhile, or a stale entry
      continue;
    }
    Task& task = task_it->second;
    // Least loaded relative to capacity; the map order breaks ties by peer id. A worker's load
    // counts the copies taken off it that it still computes (a lease run out, a backup race
    // lost): a worker that holds its tasks without answering fills up rather than being given
    // more. Quarantined workers get nothing; a worker whose result for this task was unusable,
    // or whose lease on it ran out, only when no other worker is registered to take it later.
    const auto load = [](const Worker& w) { return w.in_flight.size() + w.abandoned.size(); };
    Worker* best = nullptr;
    const PeerId* best_peer = nullptr;
    bool any_free = false, another_exists = false;
    for (auto& [peer, w] : workers_) {
      if (w.strikes >= settings_.quarantine_after || w.stopping) continue;
      const bool avoided = task.avoid.count(peer) != 0;
      another_exists = another_exists || !avoided;
      const std::size_t capacity = std::size_t{w.slots} * settings_.tasks_per_slot;
      if (load(w) >= capacity) continue;
      any_free = true;
      if (avoided) continue;
      if (best == nullptr || load(w) * best->slots < load(*best) * w.slots) {
        best = &w;
        best_peer = &peer;
      }
    }
    if (best == nullptr && !another_exists) {
      // Only avoided workers are left: try one again, by what it holds now (a lone worker gets
      // its expired task back, as its lease said).
      for (auto& [peer, w] : workers_) {
        if (w.strikes >= settings_.quarantine_after || w.stopping) continue;
        if (w.in_flight.size() >= std::size_t{w.slots} * settings_.tasks_per_slot) continue;
        if (best == nullptr ||
            w.in_flight.size() * best->slots < best->in_flight.size() * w.slots) {
          best = &w;
          best_peer = &peer;
        }
      }
    }
    if (!any_free && best == nullptr) break;
    queue_.pop_front();
    if (best == nullptr) {
      waiting.push_back(task_id);
      continue;
    }
    task.at[*best_peer] = Copy{task.next_attempt, now, now + lease};
    if (task.next_attempt > 0) ++counters_.redispatched;
    out.push_back({*best_peer, task_id, task.next_attempt, false});
    task.given[task.next_attempt] = *best_peer;
    ++task.next_attempt;
    best->in_flight.insert(task_id);
  }
  // Backups once nothing queued can be given now: the queue is empty, or holds only tasks that
  // the free workers must not take (their results for them were unusable) and that wait for a
  // busy one. An idle worker then backs up a straggler rather than sitting idle.
  const bool all_waiting = queue_.empty();
  queue_.insert(queue_.begin(), waiting.begin(), waiting.end());
  if (all_waiting) backup_stragglers(now, out);
  return out;
}

std::optional<std::chrono::steady_clock::duration> Scheduler::backup_threshold() const {
  if (settings_.backup_after <= 0 || recent_latencies_.empty()) return std::nullopt;
  std::vector<std::chrono::steady_clock::duration> sorted(recent_latencies_.begin(),
                                                          recent_latencies_.end());
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(*middle *
                                                                         settings_.backup_after);
}

const PeerId* Scheduler::backup_peer(const Task& task) const {
  const PeerId* best_peer = nullptr;
  const Worker* best = nullptr;
  for (const auto& [peer, w] : workers_) {
    // Idle: a slot with nothing in it. A worker with room in its queue but every slot busy
    // would only start the copy after its own tasks, doubling work without gaining time.
    const bool idle = w.strikes < settings_.quarantine_after && !w.stopping &&
                      w.in_flight.size() + w.abandoned.size() < w.slots;
    if (!idle || task.at.count(peer) != 0 || task.avoid.count(peer) != 0) continue;
    if (best == nullptr || w.in_flight.size() * best->slots < best->in_flight.size() * w.slots) {
      best = &w;
      best_peer = &peer;
    }
  }
  return best_peer;
}

void Scheduler::backup_stragglers(SteadyTime now, std::vector<Dispatch>& out) {
  const auto threshold = backup_threshold();
  if (!threshold) return;
  // Lone copies in flight longer than the threshold, the longest first.
  std::vector<std::pair<SteadyTime, std::uint64_t>> stragglers;
  for (const auto& [id, task] : outstanding_) {
    if (task.at.size() == 1 && now - task.at.begin()->second.sent >= *threshold)
      stragglers.emplace_back(task.at.begin()->second.sent, id);
  }
  std::sort(stragglers.begin(), stragglers.end());
  const auto lease =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(settings_.task_lease);
  for (const auto& [_, id] : stragglers) {
    Task& task = outstanding_.at(id);
    const PeerId* peer = backup_peer(task);
    if (peer == nullptr) continue;
    task.at[*peer] = Copy{task.next_attempt, now, now + lease};
    task.given[task.next_attempt] = *peer;
    out.push_back({*peer, id, task.next_attempt, true});
    ++task.next_attempt;
    workers_.at(*peer).in_flight.insert(id);
    ++counters_.backups;
  }
}

void Scheduler::drop_copy(std::uint64_t task_id, Task& task, const PeerId& peer) {
  const auto w = workers_.find(peer);
  if (w != workers_.end()) w->second.in_flight.erase(task_id);
  task.at.erase(peer);
  if (task.at.empty()) queue_.push_front(task_id);
}

std::vector<PeerId> Scheduler::expire(SteadyTime now) {
  std::vector<PeerId> dead;
  const auto silence_limit = interval() * settings_.liveness;
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (now - it->second.last_heard > silence_limit) {
      // Requeue in descending id order so that the queue front holds them in ascending order.
      const std::set<std::uint64_t> held = it->second.in_flight;
      for (auto t = held.rbegin(); t != held.rend(); ++t) {
        const auto task = outstanding_.find(*t);
        if (task != outstanding_.end() && task->second.at.count(it->first) != 0)
          drop_copy(*t, task->second, it->first);
      }
      dead.push_back(it->first);
      ++counters_.workers_lost;
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = outstanding_.rbegin(); it != outstanding_.rend(); ++it) {
    Task& task = it->second;
    std::vector<PeerId> ended;
    for (const auto& [peer, copy] : task.at)
      if (now >= copy.lease_end) ended.push_back(peer);
    counters_.leases_expired += ended.size();
    for (const auto& peer : ended) {
      if (const auto w = workers_.find(peer); w != workers_.end())
        w->second.abandoned.insert({it->first, task.at.at(peer).attempt});
      task.avoid.insert(peer);  // its requeued copy goes elsewhere if it can
      drop_copy(it->first, task, peer);
    }
  }
  return dead;
}

std::vector<PeerId> Scheduler::heartbeats_due(SteadyTime now) {
  std::vector<PeerId> due;
  for (auto& [peer, w] : workers_) {
    if (now - w.last_heartbeat_sent >= interval()) {
      w.last_heartbeat_sent = now;
      due.push_back(peer);
    }
  }
  return due;
}

SteadyTime Scheduler::next_deadline() const {
  SteadyTime next = SteadyTime::max();
  for (const auto& [_, w] : workers_) {
    next = std::min(
        {next, w.last_heartbeat_sent + interval(), w.last_heard + interval() * settings_.liveness});
  }
  for (const auto& [_, t] : outstanding_) {
    for (const auto& [peer, copy] : t.at) next = std::min(next, copy.lease_end);
  }
  // When a lone copy turns straggler, if a worker could take its backup (the condition
  // backup_stragglers() applies, so a due backup that nobody can take does not spin the loop).
  const auto threshold = backup_threshold();
  if (threshold && queue_.empty()) {
    for (const auto& [_, t] : outstanding_) {
      if (t.at.size() == 1 && backup_peer(t) != nullptr)
        next = std::min(next, t.at.begin()->second.sent + *threshold);
    }
  }
  return next;
}

}  // namespace longjump
