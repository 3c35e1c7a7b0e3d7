// docs/design.md §5 and §9: no message from a peer stops or stalls the master, and the master
// stays small. A real master (zdt1, no local workers, on 127.0.0.1) is flooded by one DEALER with
// garbage of every kind (garbage_mix.hpp) while a second sends frames over ZMQ_MAXMSGSIZE; its
// VmRSS and VmHWM are read from /proc/PID/status before, during and after. Then a real worker
// joins, and the run must end as an undisturbed run does, every garbage message counted once
// under its reason (in the end-of-run `service:` line, and in `longjump_frames_dropped_total` of
// its --metrics, scraped before the worker joins), and the log summarised rather than a line per
// message.
//
// A million messages (label integration, in CI: about 15 s). The memory figures are printed as
// `rss:` lines, the time the flood took as a `flood:` line (bench/RESULTS.md).
#include <httplib.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/envelope.hpp"
#include "tests/integration/garbage_mix.hpp"
#include "tests/integration/harness.hpp"
#include "tests/support/prometheus_text.hpp"

namespace longjump::it {
namespace {

// What may grow, and why (bench/RESULTS.md, "The master under a flood of garbage"). The master
// keeps nothing per message or per stranger, so the garbage can only cost it buffers:
// - ZeroMQ's queue of unread messages on the flood's connection (ZMQ_RCVHWM, 1000 messages of
//   1.2 KB on average here, the largest a 388 KiB frame), and the allocator's arenas of the
//   threads that allocate them, which keep freed memory for reuse: kPeakGrowthBound_KiB over the
//   master's size before the flood, at most, and kResidualGrowthBound_KiB once it is over.
// - Nothing that grows with the number of messages: from the flood's half-way point to its end
//   VmRSS may not grow by more than kSteadyGrowthBound_KiB, which a leak of 2 bytes per message
//   exceeds over a million.
constexpr long kPeakGrowthBound_KiB = 8 * 1024;
constexpr long kResidualGrowthBound_KiB = 4 * 1024;
constexpr long kSteadyGrowthBound_KiB = 1024;

struct Sample {
  std::string phase;
  std::uint64_t messages = 0;
  MemoryStatus memory;
};

class GarbageFlood : public IntegrationTest {
 protected:
  void flood_and_check(std::uint64_t messages, std::uint64_t oversized);

 private:
  void sample(pid_t pid, const std::string& phase, std::uint64_t messages) {
    const auto memory = memory_status(pid);
    ASSERT_TRUE(memory.has_value()) << "the master is gone (" << phase << ")";
    samples_.push_back({phase, messages, *memory});
    std::printf("rss: %-8s messages %8llu  VmRSS %7ld KiB  VmHWM %7ld KiB\n", phase.c_str(),
                static_cast<unsigned long long>(messages), memory->vm_rss_KiB, memory->vm_hwm_KiB);
    std::fflush(stdout);
  }
  std::vector<Sample> samples_;
};

// The master's metrics at 127.0.0.1:port, read by tests/support's reader; fails the test if none.
std::optional<prom::Exposition> scrape(int port) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(5, 0);
  const auto response = client.Get("/metrics");
  if (!response || response->status != 200) {
    ADD_FAILURE() << "no metrics at 127.0.0.1:" << port;
    return std::nullopt;
  }
  return prom::parse(response->body);
}

// Receives until nothing came for `quiet` (bounded by `limit`): the Rejects of the flood, in
// order, so that the last one means the master has read everything before it.
std::uint64_t drain(zmq::socket_t& socket, std::chrono::milliseconds quiet,
                    std::chrono::milliseconds limit) {
  std::uint64_t received = 0;
  auto last = std::chrono::steady_clock::now();
  const auto end = last + limit;
  while (std::chrono::steady_clock::now() < end &&
         std::chrono::steady_clock::now() - last < quiet) {
    zmq::message_t message;
    if (socket.recv(message, zmq::recv_flags::none)) {  // rcvtimeo 200 ms
      ++received;
      last = std::chrono::steady_clock::now();
    }
  }
  return received;
}

void GarbageFlood::flood_and_check(std::uint64_t messages, std::uint64_t oversized) {
  RunSpec spec;
  spec.seed = 51;
  spec.generations = 10;
  spec.local_workers = 0;
  RunSpec reference = spec;
  const int metrics_port = free_tcp_port();
  spec.extra = {"--metrics", "127.0.0.1:" + std::to_string(metrics_port)};
  reference.local_workers = 2;
  DisturbedRun run = start_disturbed_run(spec, reference);
  ASSERT_FALSE(HasFailure());
  Process* master = run.master.get();
  const std::string& endpoint = run.endpoint;
  std::this_thread::sleep_for(1s);  // past its start: the first batch is queued, waiting
  sample(master->pid(), "before", 0);

  zmq::context_t context;
  zmq::socket_t flood = test_dealer(context, "it-flood", endpoint);
  flood.set(zmq::sockopt::sndtimeo, 30000);  // a master that stops reading fails the test
  GarbageMix mix(7);
  std::uint64_t rejects = 0;
  const auto flood_start = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < messages; ++i) {
    const GarbageMessage m = mix.next();
    for (std::size_t f = 0; f < m.frames.size(); ++f) {
      const auto flags = f + 1 < m.frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none;
      ASSERT_TRUE(flood.send(zmq::buffer(m.frames[f]), flags))
          << "the master stopped reading after " << i << " messages: " << master->describe();
    }
    for (zmq::message_t reply; flood.recv(reply, zmq::recv_flags::dontwait);) ++rejects;
    if ((i + 1) % (messages / 10) == 0) sample(master->pid(), "during", i + 1);
  }
  std::printf(
      "flood: %llu messages sent in %.1f s\n", static_cast<unsigned long long>(messages),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - flood_start).count());
  // Frames over the cap: ZeroMQ cuts each connection before the master's code sees a byte.
  zmq::socket_t huge = test_dealer(context, "it-flood-oversized", endpoint);
  huge.set(zmq::sockopt::reconnect_ivl, 10);
  const std::string too_big(kMaxMessageBytes + 1, '\x07');
  for (std::uint64_t i = 0; i < oversized; ++i) {
    huge.send(zmq::buffer(too_big), zmq::send_flags::dontwait);
    std::this_thread::sleep_for(20ms);
  }
  rejects += drain(flood, 2s, 120s);
  sample(master->pid(), "after", messages);
  EXPECT_GT(rejects, 0u) << "no Reject for any message of another protocol version";
  ASSERT_TRUE(master->running()) << "the flood ended the run: " << master->describe();
  // The drops by reason on the metrics board: the event loop publishes every 100 ms or so.
  std::this_thread::sleep_for(500ms);
  const auto metrics = scrape(metrics_port);
  ASSERT_TRUE(metrics.has_value());
  const auto on_board = [&](const std::string& reason) {
    return metrics->value("longjump_frames_dropped_total", {{"reason", reason}});
  };
  double board_total = 0;
  for (const auto& series : metrics->family("longjump_frames_dropped_total").samples) {
    board_total += series.value;
  }
  EXPECT_EQ(board_total, static_cast<double>(messages));
  EXPECT_EQ(on_board("wrong_version"), static_cast<double>(mix.made(GarbageKind::kWrongVersion)));
  EXPECT_EQ(on_board("frame_count"), static_cast<double>(mix.made(GarbageKind::kMultiFrame)));
  EXPECT_EQ(metrics->value("longjump_workers_rejected_total"),
            static_cast<double>(mix.made(GarbageKind::kWrongVersion)));

  const std::vector<std::string> env = {"LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(::getpid())};
  auto worker = start(worker_binary(), "worker", {"--connect", endpoint}, env);
  const ExitStatus status = master->wait(120s);
  ASSERT_TRUE(status.ok()) << master->describe();
  EXPECT_TRUE(worker->wait(20s).ok()) << worker->describe();
  expect_same_results(run.expected, run.out);

  // Every message that reached the master's code is counted once, under its reason.
  const std::string err = master->stderr_text();
  if (const auto at = err.find("service: "); at != std::string::npos) {
    std::printf("%s\n", err.substr(at, err.find('\n', at) - at).c_str());
  }
  std::printf("stderr: %zu lines\n",
              static_cast<std::size_t>(std::count(err.begin(), err.end(), '\n')));
  const auto counted = [&](const std::string& reason) {
    return service_counter(err, reason).value_or(0);
  };
  EXPECT_EQ(dropped_frames(err).value_or(0), messages) << err;
  EXPECT_EQ(counted("wrong_version"), mix.made(GarbageKind::kWrongVersion));
  EXPECT_EQ(counted("unknown_body"), mix.made(GarbageKind::kUnknownBody));
  EXPECT_EQ(counted("not_registered"), mix.made(GarbageKind::kNotRegistered));
  EXPECT_EQ(counted("frame_count"), mix.made(GarbageKind::kMultiFrame));
  EXPECT_EQ(counted("not_protobuf") + counted("no_body"),
            mix.made(GarbageKind::kRandomBytes) + mix.made(GarbageKind::kTruncated) +
                mix.made(GarbageKind::kNoBody) + mix.made(GarbageKind::kLarge));
  EXPECT_EQ(counted("workers rejected"), mix.made(GarbageKind::kWrongVersion));
  // The log: the first few of each reason and a summary every 10 s, not a line per message.
  std::size_t drop_lines = 0;
  for (std::size_t at = err.find("dropped "); at != std::string::npos;
       at = err.find("dropped ", at + 1)) {
    ++drop_lines;
  }
  EXPECT_LE(drop_lines, 100u) << tail(err, 60);

  // Memory: the peak over the whole flood, what is left once it is over, and the growth over
  // its second half.
  const MemoryStatus& before = samples_.front().memory;
  const MemoryStatus& after = samples_.back().memory;
  const auto half = std::find_if(samples_.begin(), samples_.end(), [&](const Sample& x) {
    return x.phase == "during" && x.messages >= messages / 2;
  });
  ASSERT_NE(half, samples_.end());
  const MemoryStatus& half_way = half->memory;
  EXPECT_LE(after.vm_hwm_KiB - before.vm_rss_KiB, kPeakGrowthBound_KiB)
      << "VmHWM grew from " << before.vm_rss_KiB << " KiB to " << after.vm_hwm_KiB << " KiB";
  EXPECT_LE(after.vm_rss_KiB - before.vm_rss_KiB, kResidualGrowthBound_KiB)
      << "VmRSS grew from " << before.vm_rss_KiB << " KiB to " << after.vm_rss_KiB << " KiB";
  EXPECT_LE(after.vm_rss_KiB - half_way.vm_rss_KiB, kSteadyGrowthBound_KiB)
      << "VmRSS grew from " << half_way.vm_rss_KiB << " KiB half-way to " << after.vm_rss_KiB
      << " KiB at the end: it grows with the number of messages";
}

TEST_F(GarbageFlood, MasterMemoryStaysFlatUnderAMillionGarbageMessagesAndTheRunEndsAsUndisturbed) {
  flood_and_check(1000000, 50);
}

// Every held connection costs the master a file descriptor, and it cannot close one peer's: with
// a soft limit of 256 (1024 is common), a few hundred connections made its next checkpoint write
// fail (EMFILE) and stopped the run. It raises its soft limit to the hard one at start
// (common/open_file_limit.hpp); its children inherit the test's low limit until then.
TEST_F(GarbageFlood, TheMasterRaisesItsOpenFileLimitToTheHardOne) {
  rlimit limit{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &limit), 0);
  if (limit.rlim_max != RLIM_INFINITY && limit.rlim_max <= 256) GTEST_SKIP() << "hard limit 256";
  const rlimit saved = limit;
  limit.rlim_cur = 256;
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &limit), 0);
  RunSpec spec;
  spec.local_workers = 1;
  spec.generations = 200;
  spec.delay_ms = 20;
  auto master = start_master("master", spec.args(dir() / "run"));
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &saved), 0);
  ASSERT_TRUE(wait_for_generation(*master, 1)) << master->describe();
  std::ifstream limits("/proc/" + std::to_string(master->pid()) + "/limits");
  std::string line, soft;
  while (std::getline(limits, line)) {
    if (line.rfind("Max open files", 0) == 0) {
      std::istringstream fields(line.substr(std::string("Max open files").size()));
      fields >> soft;
    }
  }
  master->signal(SIGINT);
  master->wait(30s);
  ASSERT_FALSE(soft.empty());
  EXPECT_NE(soft, "256");
  EXPECT_TRUE(soft == "unlimited" || std::stoull(soft) > 256u) << soft;
}

}  // namespace
}  // namespace longjump::it
