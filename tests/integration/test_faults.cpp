// docs/design.md §2, §5, §7: workers come and go (killed local workers are replaced, remote workers
// join late), garbage on the master's socket is counted and dropped, and a worker fed garbage by
// a (fake) master drops it too; none of it changes the results.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <thread>
#include <zmq.hpp>

#include "common/config.hpp"
#include "common/envelope.hpp"
#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "tests/integration/harness.hpp"

namespace longjump::it {
namespace {

using Faults = IntegrationTest;

TEST_F(Faults, LocalWorkerKilledMidTaskIsReplacedAndResultsAreIdentical) {
  RunSpec spec;
  spec.seed = 21;
  spec.generations = 12;
  spec.delay_ms = 50;  // every task takes 50 ms: a worker is killed in the middle of one
  spec.local_workers = 2;
  RunSpec reference = spec;
  reference.delay_ms = 0;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());

  const fs::path out = dir() / "run";
  auto master = start_master("run", spec.args(out));
  ASSERT_TRUE(wait_for_generation(*master, 3)) << master->describe();
  const std::vector<pid_t> workers = wait_for_local_workers(*master, 2);
  ASSERT_EQ(workers.size(), 2u) << master->describe();
  // Kill it just after a generation boundary: the next generation's tasks were handed out at
  // once (2 per worker slot), so the victim dies 25 ms into a 50 ms task with another queued.
  const unsigned boundary = last_generation(master->stdout_text()) + 1;
  ASSERT_TRUE(wait_for_generation(*master, boundary)) << master->describe();
  std::this_thread::sleep_for(25ms);
  const pid_t victim = workers.front();
  ASSERT_EQ(::kill(victim, SIGKILL), 0);

  // The master reaps it and starts a replacement.
  std::vector<pid_t> now;
  const bool replaced = wait_until(
      [&] {
        now = children_of(master->pid(), "longjump-worke");
        return (now.size() == 2 && std::find(now.begin(), now.end(), victim) == now.end()) ||
               !master->running();
      },
      15s);
  EXPECT_TRUE(replaced && now.size() == 2 && std::find(now.begin(), now.end(), victim) == now.end())
      << "no replacement for the killed worker " << victim << ": " << master->describe();

  const ExitStatus status = master->wait(90s);
  ASSERT_TRUE(status.ok()) << master->describe();
  const std::string err = master->stderr_text();
  EXPECT_NE(err.find("local worker pid " + std::to_string(victim) + " killed by signal 9"),
            std::string::npos)
      << err;
  EXPECT_GE(service_counter(err, "lost").value_or(0), 1u) << err;
  // Its tasks ran elsewhere: backed up as stragglers by the idle worker, or re-dispatched when
  // it was declared dead. (Once backed up, the copies it held count against its capacity, so
  // the dead identity is given nothing more to re-dispatch.)
  EXPECT_GE(service_counter(err, "tasks re-dispatched").value_or(0) +
                service_counter(err, "task backups").value_or(0),
            1u)
      << err;
  EXPECT_GE(service_counter(err, "workers joined").value_or(0), 3u) << err;
  expect_same_results(expected, out);
}

// A local worker that cannot be restarted for a while (here its binary made unexecutable, as a
// failing posix_spawn would be for want of processes or memory) does not end the run: the
// master warns, goes on with the worker it has, and restarts it once it can. (Before, the
// spawn's error ended the run with exit 2.)
TEST_F(Faults, ALocalWorkerThatCannotBeRestartedForAWhileDoesNotEndTheRun) {
  RunSpec spec;
  spec.seed = 23;
  spec.generations = 30;
  spec.delay_ms = 30;
  spec.local_workers = 2;
  RunSpec reference = spec;
  reference.delay_ms = 0;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());
  // The master starts the worker beside it: a copy of both, whose worker can be taken away.
  const fs::path bin = dir() / "bin";
  fs::create_directories(bin);
  fs::copy_file(master_binary(), bin / "longjump-master");
  fs::copy_file(worker_binary(), bin / "longjump-worker");
  const fs::path out = dir() / "run";
  auto master = start(bin / "longjump-master", "run", spec.args(out));
  ASSERT_TRUE(wait_for_generation(*master, 3)) << master->describe();
  const std::vector<pid_t> workers = wait_for_local_workers(*master, 2);
  ASSERT_EQ(workers.size(), 2u) << master->describe();
  fs::permissions(bin / "longjump-worker", fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_EQ(::kill(workers.front(), SIGKILL), 0);
  EXPECT_TRUE(wait_until(
      [&] {
        const std::string err = master->stderr_text();
        return (err.find("cannot start") != std::string::npos &&
                err.find("trying again in") != std::string::npos) ||
               !master->running();
      },
      15s))
      << master->describe();
  ASSERT_TRUE(master->running()) << "the run ended: " << master->describe();
  fs::permissions(bin / "longjump-worker", fs::perms::owner_all);
  ASSERT_TRUE(master->wait(90s).ok()) << master->describe();
  EXPECT_GE(service_counter(master->stderr_text(), "workers joined").value_or(0), 3u)
      << master->describe();
  expect_same_results(expected, out);
}

// A worker stopped (SIGTERM, as `docker compose stop` or a scaled-down Deployment sends) while it
// evaluates finishes the evaluation, and its result counts: its heartbeats say it is stopping, so
// the master gives its tasks to the other worker at once instead of waiting, and does not take
// it for dead while it runs. Each evaluation takes 3.5 s, longer than the 3 s after which a
// silent worker is declared dead: before, the master did just that, and dropped the result as a
// stranger's.
TEST_F(Faults, AStoppedWorkerFinishesItsEvaluationWhoseResultCounts) {
  RunSpec spec;
  spec.seed = 33;
  spec.population = 2;
  spec.generations = 2;
  spec.delay_ms = 3500;
  spec.local_workers = 0;
  RunSpec reference = spec;
  reference.delay_ms = 0;
  reference.local_workers = 2;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());

  const fs::path out = dir() / "run";
  std::string endpoint;
  auto master = start_bound_master(spec, out, endpoint);
  ASSERT_FALSE(HasFailure());
  // The worker to stop joins first and is given both of the first generation's tasks (one slot,
  // two tasks a slot): it runs one and holds the other. Started together, the other worker could
  // join first and take both, and the stopped one then had nothing running (a failure seen in CI).
  auto stopped = start_remote_worker("stopped", endpoint);
  ASSERT_TRUE(wait_until(
      [&] { return count_occurrences(master->stderr_text(), "joined with 1 slots") >= 1; }, 20s))
      << master->describe();
  auto other = start_remote_worker("other", endpoint);
  ASSERT_TRUE(wait_until(
      [&] { return count_occurrences(master->stderr_text(), "joined with 1 slots") >= 2; }, 20s))
      << master->describe();
  std::this_thread::sleep_for(1s);
  stopped->signal(SIGTERM);
  const ExitStatus status = stopped->wait(20s);
  EXPECT_TRUE(status.ok()) << stopped->describe();
  EXPECT_NE(stopped->stderr_text().find("waiting for 1 running"), std::string::npos)
      << stopped->describe();
  ASSERT_TRUE(master->wait(60s).ok()) << master->describe();
  EXPECT_TRUE(other->wait(20s).ok()) << other->describe();
  const std::string err = master->stderr_text();
  EXPECT_NE(err.find("is stopping: its "), std::string::npos) << err;
  EXPECT_NE(err.find("has stopped"), std::string::npos) << err;
  EXPECT_EQ(service_counter(err, "lost").value_or(99), 0u) << err;
  expect_same_results(expected, out);
}

TEST_F(Faults, RemoteWorkersJoiningLateServeTheRunAndExitOnShutdown) {
  RunSpec spec;
  spec.seed = 31;
  spec.generations = 20;
  spec.delay_ms = 20;
  spec.local_workers = 0;
  RunSpec reference = spec;
  reference.delay_ms = 0;
  reference.local_workers = 2;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());

  const fs::path out = dir() / "run";
  std::string endpoint;
  auto master = start_bound_master(spec, out, endpoint);
  ASSERT_FALSE(HasFailure());
  auto first = start_remote_worker("worker1", endpoint);
  ASSERT_TRUE(wait_for_generation(*master, 2)) << master->describe() << first->describe();
  std::this_thread::sleep_for(2s);  // "a couple of seconds late"
  ASSERT_TRUE(master->running()) << "the run ended before the second worker came: "
                                 << master->describe();
  auto second = start_remote_worker("worker2", endpoint, {"--slots", "2"});

  const ExitStatus status = master->wait(60s);
  ASSERT_TRUE(status.ok()) << master->describe();
  // The master's Shutdown ends both workers with exit code 0.
  EXPECT_TRUE(first->wait(20s).ok()) << first->describe();
  EXPECT_TRUE(second->wait(20s).ok()) << second->describe();
  EXPECT_NE(first->stderr_text().find("master shut the run down"), std::string::npos)
      << first->describe();
  EXPECT_NE(second->stderr_text().find("master shut the run down"), std::string::npos)
      << second->describe();

  const std::string progress = master->stdout_text();
  EXPECT_NE(progress.find("workers 1 "), std::string::npos) << progress;
  EXPECT_NE(progress.find("workers 2 "), std::string::npos) << progress;
  EXPECT_EQ(service_counter(master->stderr_text(), "workers joined").value_or(0), 2u)
      << master->describe();
  expect_same_results(expected, out);
}

// Receives until a Reject arrives or `timeout` passes; returns its reason, or nullopt.
std::optional<std::string> await_reject(zmq::socket_t& socket, std::chrono::milliseconds timeout) {
  std::optional<std::string> reason;
  wait_until(
      [&] {
        zmq::message_t frame;
        if (!socket.recv(frame, zmq::recv_flags::none)) return false;
        const DecodedEnvelope decoded = decode_envelope(frame.to_string_view());
        if (decoded.envelope && decoded.envelope->has_reject())
          reason = decoded.envelope->reject().reason();
        return reason.has_value();
      },
      timeout, 0ms);
  return reason;
}

std::string random_bytes(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::string bytes(n, '\0');
  for (auto& b : bytes) b = static_cast<char>(rng() & 0xFFu);
  return bytes;
}

std::string wrong_version_hello() {
  v1::Envelope envelope;
  envelope.set_protocol_version(static_cast<v1::ProtocolVersion>(2));
  envelope.mutable_hello()->set_worker_id("integration-test-imposter");
  envelope.mutable_hello()->set_slots(1);
  return envelope.SerializeAsString();  // not encode_envelope: that would stamp the right version
}

// A worker started before its master (compose and Kubernetes start them in any order), or whose
// master is gone, waits for it without spinning: over 4 s of connection attempts to a port
// nothing listens on it uses a fraction of a core's second. (Before its Welcome it polled with a
// zero timeout, waiting for a heartbeat not yet due: 40 % of a core.)
TEST_F(Faults, AWorkerWaitingForItsMasterDoesNotSpin) {
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  auto worker = start_remote_worker("waiting", endpoint);
  std::this_thread::sleep_for(1s);  // past its start (a sanitized build's takes a while)
  const auto started_s = cpu_time_s(worker->pid());
  std::this_thread::sleep_for(4s);
  ASSERT_TRUE(worker->running()) << worker->describe();
  const auto cpu_s = cpu_time_s(worker->pid());
  ASSERT_TRUE(started_s.has_value() && cpu_s.has_value()) << worker->describe();
  EXPECT_LT(*cpu_s - *started_s, 0.4) << "the waiting worker used " << *cpu_s - *started_s
                                      << " s of CPU in 4 s: " << worker->describe();
  EXPECT_NE(worker->stderr_text().find("not answering; reconnecting"), std::string::npos)
      << worker->describe();
}

// A worker that cannot start the thread that builds its evaluator keeps the tasks that wait for
// it, tries again with a doubling wait, and serves the run once it can. Here its address space is
// limited to 2 MiB more than it maps once started, so no thread stack fits: what a worker short
// of memory or processes meets. (Before, std::async's system_error ended the worker, and a build
// that ran out of memory refused its config for the rest of the worker's life.)
TEST_F(Faults, AWorkerShortOfResourcesBuildsItsEvaluatorOnceItCan) {
  RunSpec spec;
  spec.seed = 25;
  spec.generations = 5;
  spec.local_workers = 0;
  RunSpec reference = spec;
  reference.local_workers = 2;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());

  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  auto worker = start_remote_worker("short", endpoint);
  std::this_thread::sleep_for(1s);  // its pool's threads are up, and it waits for its master
  const auto memory = memory_status(worker->pid());
  ASSERT_TRUE(memory.has_value()) << worker->describe();
  ::rlimit limit{static_cast<rlim_t>(memory->vm_size_KiB + 2048) * 1024, RLIM_INFINITY};
  ASSERT_EQ(::prlimit(worker->pid(), RLIMIT_AS, &limit, nullptr), 0) << std::strerror(errno);

  const fs::path out = dir() / "run";
  auto master = start_master_on("run", spec.args(out), endpoint);
  EXPECT_TRUE(wait_until(
      [&] {
        return worker->stderr_text().find("failed for want of resources") != std::string::npos ||
               !worker->running();
      },
      20s))
      << worker->describe();
  std::this_thread::sleep_for(1500ms);  // a second try fails too
  ASSERT_TRUE(worker->running()) << worker->describe();
  EXPECT_NE(worker->stderr_text().find("trying again in 2 s"), std::string::npos)
      << worker->describe();
  limit.rlim_cur = RLIM_INFINITY;
  ASSERT_EQ(::prlimit(worker->pid(), RLIMIT_AS, &limit, nullptr), 0) << std::strerror(errno);

  ASSERT_TRUE(master->wait(60s).ok()) << master->describe();
  EXPECT_TRUE(worker->wait(20s).ok()) << worker->describe();
  EXPECT_EQ(worker->stderr_text().find("UNAVAILABLE"), std::string::npos) << worker->describe();
  expect_same_results(expected, out);
}

// A master that no worker reaches (the workers given a wrong address, say) does not wait in
// silence: after 10 s it says how many tasks wait, that no worker is connected, and where it
// listens.
TEST_F(Faults, AMasterNoWorkerReachesSaysSoAndWhereItListens) {
  RunSpec spec;
  spec.local_workers = 0;
  std::string endpoint;
  auto master = start_bound_master(spec, dir() / "run", endpoint);
  ASSERT_FALSE(HasFailure());
  const std::string needle =
      "20 of this generation's 20 tasks wait, and no worker can take them: "
      "0 connected, 0 quarantined. The master listens on " +
      endpoint;
  EXPECT_TRUE(wait_until(
      [&] { return master->stderr_text().find(needle) != std::string::npos || !master->running(); },
      20s))
      << master->describe();
  master->signal(SIGINT);
  EXPECT_TRUE(master->wait(20s).ok()) << master->describe();
}

TEST_F(Faults, GarbageFramesAreCountedAndDroppedWithoutHarm) {
  RunSpec spec;
  spec.seed = 41;
  spec.generations = 15;
  spec.delay_ms = 20;  // ~6 s with one worker: the garbage arrives mid-run
  spec.local_workers = 1;
  RunSpec reference = spec;
  reference.delay_ms = 0;
  reference.local_workers = 2;
  const fs::path expected = reference_run("reference", reference);
  ASSERT_FALSE(HasFailure());

  const fs::path out = dir() / "run";
  std::string endpoint;
  auto master = start_bound_master(spec, out, endpoint);
  ASSERT_FALSE(HasFailure());
  ASSERT_TRUE(wait_for_generation(*master, 1)) << master->describe();

  zmq::context_t context;
  unsigned reached_application = 0;  // garbage messages the master's code must see and drop
  {
    // One peer that never says Hello sends several kinds of garbage, in order.
    zmq::socket_t a = test_dealer(context, "it-garbage-a", endpoint);
    std::string junk = random_bytes(1000, 1);
    junk[0] = '\x07';  // field 0, wire type 7: never a valid protobuf
    a.send(zmq::buffer(junk), zmq::send_flags::none);
    ++reached_application;
    // A multi-frame message, even one starting with a valid Hello, is not a longjump message
    // (and must not register the peer: the Result below is still from a stranger).
    v1::Envelope hello;
    hello.mutable_hello()->set_worker_id("integration-test-multiframe");
    hello.mutable_hello()->set_slots(1);
    a.send(zmq::buffer(encode_envelope(hello)), zmq::send_flags::sndmore);
    a.send(zmq::buffer(std::string("second frame")), zmq::send_flags::none);
    ++reached_application;
    v1::Envelope result;
    result.mutable_result()->set_task_id(12345);
    result.mutable_result()->set_status(v1::OK);
    result.mutable_result()->add_objectives(0.0);
    result.mutable_result()->add_objectives(0.0);
    a.send(zmq::buffer(encode_envelope(result)), zmq::send_flags::none);
    ++reached_application;
    // An empty frame parses as an Envelope of protocol version 0: rejected.
    a.send(zmq::buffer(std::string()), zmq::send_flags::none);
    ++reached_application;
    a.send(zmq::buffer(wrong_version_hello()), zmq::send_flags::none);
    ++reached_application;
    // Frames are handled in order: the second Reject proves all of the above were read.
    const auto first_reject = await_reject(a, 15s);
    ASSERT_TRUE(first_reject.has_value())
        << "no Reject for the empty frame: " << master->describe();
    const auto second_reject = await_reject(a, 15s);
    ASSERT_TRUE(second_reject.has_value())
        << "no Reject for protocol version 2: " << master->describe();
    EXPECT_NE(second_reject->find("protocol version 2"), std::string::npos) << *second_reject;

    // A frame over the cap (kMaxMessageBytes): ZeroMQ (maxmsgsize) cuts the connection before
    // the master's code sees it, so it is not counted here.
    zmq::socket_t b = test_dealer(context, "it-garbage-huge", endpoint);
    b.send(zmq::buffer(random_bytes(kMaxMessageBytes + 1, 2)), zmq::send_flags::none);

    // Raw TCP bytes that are not even ZMTP.
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port =
        htons(static_cast<std::uint16_t>(std::stoi(endpoint.substr(endpoint.rfind(':') + 1))));
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    const std::string noise = random_bytes(64 * 1024, 3);
    (void)::send(fd, noise.data(), noise.size(), MSG_NOSIGNAL);  // the master may hang up early
    std::this_thread::sleep_for(200ms);
    ::close(fd);

    // After all that the master still answers: another stranger gets its Reject.
    zmq::socket_t c = test_dealer(context, "it-garbage-after", endpoint);
    c.send(zmq::buffer(wrong_version_hello()), zmq::send_flags::none);
    ++reached_application;
    ASSERT_TRUE(await_reject(c, 15s).has_value())
        << "the master stopped answering after the huge frame / raw TCP: " << master->describe();
    EXPECT_TRUE(master->running()) << "garbage ended the run early: " << master->describe();
  }

  const ExitStatus status = master->wait(60s);
  ASSERT_TRUE(status.ok()) << master->describe();
  const std::string err = master->stderr_text();
  const auto dropped = dropped_frames(err);
  ASSERT_TRUE(dropped.has_value()) << "no \"service: N frames dropped\" line: " << err;
  EXPECT_GE(*dropped, reached_application) << err;
  EXPECT_GE(service_counter(err, "workers rejected").value_or(0), 3u) << err;
  EXPECT_NE(err.find("not a protobuf Envelope"), std::string::npos) << err;
  EXPECT_NE(err.find("(expected 1)"), std::string::npos) << err;
  EXPECT_NE(err.find("has not said Hello"), std::string::npos) << err;
  expect_same_results(expected, out);
}

// A worker that says Hello and then answers every task it is given with a Result the master
// cannot use: an OK status with a NaN objective, then with an infinite one, then with the wrong
// number of objectives, then for an attempt it was not given, then UNAVAILABLE. Each is dropped and
// counted, its task goes to the real worker at once (no lease runs out: the lease here is 600 s),
// the hostile worker is quarantined at its fifth (service.quarantine_after), and the archive is the
// undisturbed run's.
TEST_F(Faults, UnusableResultsAreDroppedTheirTasksRedispatchedAndTheirWorkerQuarantined) {
  RunSpec spec;
  spec.seed = 43;
  spec.generations = 12;
  spec.delay_ms = 20;
  spec.local_workers = 1;
  RunSpec reference = spec;
  reference.delay_ms = 0;
  const fs::path expected = reference_run("reference", reference);
  write_file(dir() / "service.textproto", "service { quarantine_after: 5 }\n");
  spec.extra = {"--config", (dir() / "service.textproto").string()};
  ASSERT_FALSE(HasFailure());

  const fs::path out = dir() / "run";
  std::string endpoint;
  auto master = start_bound_master(spec, out, endpoint);
  ASSERT_FALSE(HasFailure());

  zmq::context_t context;
  zmq::socket_t hostile = test_dealer(context, "it-hostile-worker", endpoint);
  v1::Envelope hello;
  hello.mutable_hello()->set_worker_id("it-hostile-worker");
  hello.mutable_hello()->set_slots(1);
  hostile.send(zmq::buffer(encode_envelope(hello)), zmq::send_flags::none);
  unsigned answered = 0;
  wait_until(
      [&] {
        zmq::message_t frame;
        if (!hostile.recv(frame, zmq::recv_flags::none)) return !master->running();
        const DecodedEnvelope decoded = decode_envelope(frame.to_string_view());
        if (!decoded.envelope) return false;
        if (decoded.envelope->has_heartbeat()) {
          v1::Envelope beat;
          beat.mutable_heartbeat();
          hostile.send(zmq::buffer(encode_envelope(beat)), zmq::send_flags::none);
          return false;
        }
        if (!decoded.envelope->has_task()) return decoded.envelope->has_shutdown();
        const v1::Task& task = decoded.envelope->task();
        v1::Envelope reply;
        auto* result = reply.mutable_result();
        result->set_task_id(task.task_id());
        result->set_attempt(task.attempt());
        result->set_status(v1::OK);
        switch (answered++ % 5) {
          case 0:
            result->add_objectives(std::nan(""));
            result->add_objectives(1.0);
            break;
          case 1:
            result->add_objectives(0.5);
            result->add_objectives(std::numeric_limits<double>::infinity());
            break;
          case 2:
            result->add_objectives(0.5);
            break;
          case 3:
            result->set_attempt(task.attempt() + 7);
            result->add_objectives(0.5);
            result->add_objectives(0.5);
            break;
          default:
            result->set_status(v1::UNAVAILABLE);
            result->set_error("no such build here");
        }
        hostile.send(zmq::buffer(encode_envelope(reply)), zmq::send_flags::none);
        return false;
      },
      60s, 0ms);

  const ExitStatus status = master->wait(60s);
  ASSERT_TRUE(status.ok()) << master->describe();
  const std::string err = master->stderr_text();
  // Quarantined at the 5th; a 6th task may have been in flight: its answer is not taken.
  EXPECT_GE(answered, 5u) << "the hostile worker was given fewer than 5 tasks: " << err;
  EXPECT_EQ(service_counter(err, "unusable results").value_or(0), 5u) << err;
  EXPECT_EQ(service_counter(err, "workers quarantined").value_or(0), 1u) << err;
  EXPECT_NE(err.find("worker it-hostile-worker quarantined after 5 unusable results"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("objective 0 is nan"), std::string::npos) << err;
  EXPECT_NE(err.find("objective 1 is inf"), std::string::npos) << err;
  EXPECT_NE(err.find("1 objectives, expected 2"), std::string::npos) << err;
  EXPECT_NE(err.find("a task or attempt this worker was not given"), std::string::npos) << err;
  EXPECT_NE(err.find("the worker cannot evaluate it: no such build here"), std::string::npos)
      << err;
  EXPECT_GE(service_counter(err, "tasks re-dispatched").value_or(0), 5u) << err;
  expect_same_results(expected, out);
}

// The other direction: a fake master (a ROUTER of the test's own) feeds a real worker garbage
// between the valid messages of a conversation. The worker drops the garbage, still evaluates the
// one real task correctly, and exits 0 on Shutdown.
class FakeMaster {
 public:
  explicit FakeMaster(zmq::context_t& context) : router_(context, zmq::socket_type::router) {
    router_.set(zmq::sockopt::linger, 1000);
    router_.set(zmq::sockopt::rcvtimeo, 100);
    router_.bind("tcp://127.0.0.1:*");
    endpoint_ = router_.get(zmq::sockopt::last_endpoint);
  }
  const std::string& endpoint() const { return endpoint_; }
  const std::string& peer() const { return peer_; }

  // The next envelope from the worker that is not a Heartbeat, within `timeout`.
  std::optional<v1::Envelope> next(std::chrono::milliseconds timeout) {
    std::optional<v1::Envelope> got;
    wait_until(
        [&] {
          zmq::message_t identity, body;
          if (!router_.recv(identity, zmq::recv_flags::none)) return false;
          if (!identity.more() || !router_.recv(body, zmq::recv_flags::none)) return false;
          peer_ = identity.to_string();
          const DecodedEnvelope decoded = decode_envelope(body.to_string_view());
          if (!decoded.envelope || decoded.envelope->has_heartbeat()) return false;
          got = *decoded.envelope;
          return true;
        },
        timeout, 0ms);
    return got;
  }
  void send_frames(const std::vector<std::string>& frames) {
    router_.send(zmq::buffer(peer_), zmq::send_flags::sndmore);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      router_.send(zmq::buffer(frames[i]),
                   i + 1 < frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
    }
  }
  void send(const v1::Envelope& envelope) { send_frames({encode_envelope(envelope)}); }

 private:
  zmq::socket_t router_;
  std::string endpoint_;
  std::string peer_;
};

// A Welcome asking for heartbeats no master of this build asks for (a NaN or zero interval, which
// would keep the worker from ever noticing a lost master, or spin it) is not followed: the worker
// says which field and what is allowed, and exits 1, as after a Reject.
TEST_F(Faults, AWorkerLeavesAMasterWhoseWelcomeItCannotFollow) {
  struct Case {
    double interval_s;
    unsigned liveness;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {std::nan(""), 3, "heartbeat_interval_s = nan (allowed: 0.01 to 60)"},
      {0.0, 3, "heartbeat_interval_s = 0 (allowed: 0.01 to 60)"},
      {1.0, 0, "heartbeat_liveness = 0 (allowed: 1 to 100)"},
  };
  const std::vector<std::string> env = {"LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(::getpid())};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    zmq::context_t context;
    FakeMaster master(context);
    auto worker =
        start(worker_binary(), "worker" + std::to_string(i), {"--connect", master.endpoint()}, env);
    const auto hello = master.next(15s);
    ASSERT_TRUE(hello && hello->has_hello()) << worker->describe();
    v1::Envelope welcome;
    welcome.mutable_welcome()->set_heartbeat_interval_s(c.interval_s);
    welcome.mutable_welcome()->set_heartbeat_liveness(c.liveness);
    master.send(welcome);
    const auto status = worker->wait(10s);
    EXPECT_TRUE(status.exited && status.code == 1) << worker->describe();
    EXPECT_NE(worker->stderr_text().find(c.needle), std::string::npos) << worker->describe();
  }
}

v1::Envelope task_envelope(std::uint64_t id, const std::string& hash, const std::string& genome) {
  v1::Envelope e;
  e.mutable_task()->set_task_id(id);
  e.mutable_task()->set_attempt(1);
  e.mutable_task()->set_config_hash(hash);
  e.mutable_task()->set_genome(genome);
  return e;
}

TEST_F(Faults, WorkerDropsGarbageFromItsMasterAndStillServes) {
  RunConfig layered = load_preset("zdt1");
  layered.set_population(20);
  const RunConfig config = make_effective(layered);
  const std::string hash = config_hash(config);
  const std::string genome = pack_bits(Bits(problem_info(config).layout.total_bits(), 0));

  zmq::context_t context;
  FakeMaster master(context);
  const std::vector<std::string> env = {"LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(::getpid())};
  auto worker = start(worker_binary(), "worker", {"--connect", master.endpoint()}, env);

  const auto hello = master.next(15s);
  ASSERT_TRUE(hello && hello->has_hello()) << worker->describe();
  EXPECT_EQ(hello->hello().slots(), 1u);

  unsigned garbage = 0;
  std::string junk = random_bytes(500, 4);
  junk[0] = '\x07';
  master.send_frames({junk});
  ++garbage;
  master.send_frames({std::string()});  // protocol version 0
  ++garbage;
  v1::Envelope other_version;
  other_version.set_protocol_version(static_cast<v1::ProtocolVersion>(2));
  other_version.mutable_heartbeat();
  master.send_frames({other_version.SerializeAsString()});
  ++garbage;
  v1::Envelope out_of_protocol;  // a Hello is what workers send, not what they receive
  out_of_protocol.mutable_hello()->set_worker_id("the master?");
  out_of_protocol.mutable_hello()->set_slots(1);
  master.send(out_of_protocol);
  ++garbage;

  v1::Envelope welcome;
  welcome.mutable_welcome()->set_heartbeat_interval_s(1.0);
  welcome.mutable_welcome()->set_heartbeat_liveness(3);
  master.send(welcome);
  // A longjump message is one frame: two Tasks glued into one message are not two tasks.
  master.send_frames({encode_envelope(task_envelope(100, hash, genome)),
                      encode_envelope(task_envelope(101, hash, genome))});
  master.send(task_envelope(7, hash, genome));

  const auto request = master.next(15s);
  ASSERT_TRUE(request && request->has_config_request()) << worker->describe();
  EXPECT_EQ(request->config_request().config_hash(), hash);
  v1::Envelope reply;
  reply.mutable_config_reply()->set_config_hash(hash);
  *reply.mutable_config_reply()->mutable_config() = config;
  master.send(reply);

  std::vector<std::uint64_t> answered;
  std::optional<v1::Result> result;
  while (const auto next = master.next(result ? 500ms : 15000ms)) {
    if (!next->has_result()) continue;
    answered.push_back(next->result().task_id());
    if (next->result().task_id() == 7) result = next->result();
  }
  ASSERT_TRUE(result.has_value()) << worker->describe();
  EXPECT_EQ(answered, std::vector<std::uint64_t>{7})
      << "the worker answered tasks from a multi-frame message";
  EXPECT_EQ(result->attempt(), 1u);
  EXPECT_EQ(result->status(), v1::OK) << result->error();
  ASSERT_EQ(result->objectives_size(), 2);
  EXPECT_EQ(result->objectives(0), 0.0);  // ZDT1 at x = 0: f1 = 0, g = 1, f2 = 1
  EXPECT_EQ(result->objectives(1), 1.0);

  v1::Envelope shutdown;
  shutdown.mutable_shutdown()->set_reason("integration test over");
  master.send(shutdown);
  EXPECT_TRUE(worker->wait(15s).ok()) << worker->describe();
  const std::string err = worker->stderr_text();
  std::size_t logged = 0;
  for (std::size_t at = err.find("dropped a"); at != std::string::npos;
       at = err.find("dropped a", at + 1)) {
    ++logged;
  }
  EXPECT_GE(logged, garbage) << err;
}

// A config the worker cannot take (here: the config sent under a hash that is not its own, as a
// master of another build would send) is not a silent stall until the task's lease runs out:
// every task of it, waiting or to come, is answered UNAVAILABLE at once, with the reason.
TEST_F(Faults, WorkerAnswersUnavailableForAConfigItCannotTake) {
  RunConfig layered = load_preset("zdt1");
  layered.set_population(20);
  const RunConfig config = make_effective(layered);
  const std::string hash = config_hash(config);
  RunConfig other = layered;
  other.set_population(22);
  const RunConfig mismatched = make_effective(other);
  const std::string genome = pack_bits(Bits(problem_info(config).layout.total_bits(), 0));

  zmq::context_t context;
  FakeMaster master(context);
  const std::vector<std::string> env = {"LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(::getpid())};
  auto worker = start(worker_binary(), "worker", {"--connect", master.endpoint()}, env);
  const auto hello = master.next(15s);
  ASSERT_TRUE(hello && hello->has_hello()) << worker->describe();
  v1::Envelope welcome;
  welcome.mutable_welcome()->set_heartbeat_interval_s(1.0);
  welcome.mutable_welcome()->set_heartbeat_liveness(3);
  master.send(welcome);
  master.send(task_envelope(1, hash, genome));
  const auto request = master.next(15s);
  ASSERT_TRUE(request && request->has_config_request()) << worker->describe();
  v1::Envelope reply;
  reply.mutable_config_reply()->set_config_hash(hash);
  *reply.mutable_config_reply()->mutable_config() = mismatched;
  master.send(reply);
  master.send(task_envelope(2, hash, genome));  // after the refusal: answered at once too

  std::map<std::uint64_t, v1::Result> results;
  while (results.size() < 2) {
    const auto next = master.next(15s);
    ASSERT_TRUE(next.has_value()) << "no answer: " << worker->describe();
    if (next->has_result()) results[next->result().task_id()] = next->result();
  }
  for (const auto& [id, result] : results) {
    EXPECT_EQ(result.status(), v1::UNAVAILABLE) << id;
    EXPECT_EQ(result.attempt(), 1u);
    // Both hashes named: the one the master claimed, the one its config has here.
    EXPECT_NE(result.error().find("hashes to " + config_hash(mismatched) +
                                  " here, not to its hash " + hash),
              std::string::npos)
        << result.error();
  }
  // A reply it never asked for is dropped, not built (each build settles a bed in a thread).
  v1::Envelope unasked;
  unasked.mutable_config_reply()->set_config_hash(config_hash(mismatched));
  *unasked.mutable_config_reply()->mutable_config() = mismatched;
  master.send(unasked);
  EXPECT_TRUE(wait_until(
      [&] {
        return worker->stderr_text().find("which this worker did not ask for") != std::string::npos;
      },
      10s))
      << worker->describe();
  EXPECT_TRUE(worker->running()) << worker->describe();
}

}  // namespace
}  // namespace longjump::it
