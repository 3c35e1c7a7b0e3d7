// README "Metrics and logs": `longjump-master --metrics HOST:PORT` serves Prometheus metrics while
// it runs. A real run on zdt1 with local workers is scraped over HTTP (cpp-httplib's client)
// every few milliseconds from its start to its exit; every scrape is read by
// tests/support/prometheus_text (written from the format's documentation) and held to what the
// run's own files say, and /healthz is 200 throughout. The server alone answers GET /metrics, GET
// /healthz (503 for a board not published for a minute) and 404 to everything else; bad
// --metrics values are refused before anything runs; the archive does not depend on metrics.
#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <regex>
#include <tuple>
#include <vector>

#include "common/config.hpp"
#include "master/metrics/server.hpp"
#include "tests/integration/harness.hpp"
#include "tests/support/prometheus_text.hpp"

namespace longjump::it {
namespace {

constexpr const char* kContentType = "text/plain; version=0.0.4";

struct Scrape {
  std::string content_type;
  prom::Exposition metrics;
  int healthz_status = 0;  // GET /healthz right after it (0: no answer)
  std::string healthz_body;
};

// GETs http://127.0.0.1:port/metrics every `period` until `master` ends (bounded by `timeout`),
// keeping each 200 answer read by the exposition reader (a text it cannot read fails the test).
std::vector<Scrape> scrape_until_exit(Process& master, int port, std::chrono::milliseconds period,
                                      std::chrono::milliseconds timeout) {
  std::vector<Scrape> scrapes;
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(0, 200000);
  client.set_read_timeout(2, 0);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (master.running() && std::chrono::steady_clock::now() < deadline) {
    if (const auto response = client.Get("/metrics"); response && response->status == 200) {
      try {
        scrapes.push_back(
            {response->get_header_value("Content-Type"), prom::parse(response->body), 0, ""});
        if (const auto health = client.Get("/healthz")) {
          scrapes.back().healthz_status = health->status;
          scrapes.back().healthz_body = health->body;
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << "scrape " << scrapes.size() << " unreadable: " << e.what() << "\n"
                      << response->body;
        break;
      }
    }
    std::this_thread::sleep_for(period);
  }
  return scrapes;
}

// The status line the server at 127.0.0.1:port answers `request` (raw bytes) with.
std::string status_line(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const timeval timeout{5, 0};  // every wait has a deadline
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  std::string answer;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
      ::send(fd, request.data(), request.size(), MSG_NOSIGNAL) ==
          static_cast<ssize_t>(request.size())) {
    char buffer[256];
    for (ssize_t n; answer.find("\r\n") == std::string::npos &&
                    (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) {
      answer.append(buffer, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return answer.substr(0, answer.find("\r\n"));
}

double value(const Scrape& s, const std::string& name, const prom::Labels& labels = {}) {
  return s.metrics.value(name, labels);
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class Metrics : public IntegrationTest {};

// Every scrape of a run: the format's rules for a histogram, the latency counted once per
// evaluation, counters that never go back, the population's evaluations accounted for at every
// generation, the hypervolume that history.csv has for that generation; and a scrape at the
// run's end that equals history.csv's totals.
TEST_F(Metrics, ScrapesOfARunAgreeWithItsHistoryFromStartToEnd) {
  RunSpec spec;
  spec.seed = 61;
  spec.population = 10;
  spec.generations = 12;
  spec.delay_ms = 20;  // about 0.1 s a generation on 2 workers: many scrapes a generation
  const int port = free_tcp_port();
  // A reference point every member is inside from the start: a hypervolume that grows at once.
  spec.extra = {"--metrics", "127.0.0.1:" + std::to_string(port), "--hypervolume-reference",
                "10,10"};
  const fs::path out = dir() / "run";
  auto master = start_master("master", spec.args(out));
  const auto scrapes = scrape_until_exit(*master, port, 5ms, 60s);
  ASSERT_TRUE(master->wait(10s).ok()) << master->describe();
  ASSERT_GE(scrapes.size(), 10u) << master->describe();

  const auto history = parse_csv(read_file(out / "history.csv"));
  ASSERT_EQ(history.size(), spec.generations + 1u);
  const double population = spec.population;
  double previous_evaluations = 0, previous_hits = 0, previous_generation = 0;
  std::size_t with_all_workers = 0, increases = 0;
  for (std::size_t i = 0; i < scrapes.size(); ++i) {
    const Scrape& s = scrapes[i];
    SCOPED_TRACE("scrape " + std::to_string(i));
    EXPECT_TRUE(s.content_type.starts_with(kContentType)) << s.content_type;
    // A master whose loop turns is healthy from its start to its exit (the master may have
    // closed the server between the two requests at the end).
    if (s.healthz_status != 0 || i + 1 < scrapes.size()) {
      EXPECT_EQ(s.healthz_status, 200) << s.healthz_body;
      EXPECT_TRUE(s.healthz_body.starts_with("ok: ")) << s.healthz_body;
    }
    for (const auto& [name, family] : s.metrics.families) {
      EXPECT_TRUE(name.starts_with("longjump_")) << name;
      EXPECT_TRUE(family.help.has_value()) << name;
      EXPECT_NE(family.type, "untyped") << name;
    }
    const double evaluations = value(s, "longjump_evaluations_total");
    const double hits = value(s, "longjump_cache_hits_total");
    const double generation = value(s, "longjump_generation");
    const auto latency = prom::histogram(s.metrics, "longjump_evaluation_latency_seconds");
    ASSERT_FALSE(latency.buckets.empty());
    double le = -1, cumulative = 0;
    for (const auto& [bound, count] : latency.buckets) {
      EXPECT_GT(bound, le);
      EXPECT_GE(count, cumulative) << "le " << bound << ": buckets are not cumulative";
      le = bound;
      cumulative = count;
    }
    EXPECT_TRUE(std::isinf(le)) << "the last bucket is not le=\"+Inf\"";
    EXPECT_EQ(cumulative, latency.count);
    EXPECT_EQ(latency.count, evaluations) << "one latency per accepted result";
    EXPECT_GE(latency.sum, 0.02 * evaluations) << "each evaluation sleeps 20 ms";
    EXPECT_GE(evaluations, previous_evaluations);
    EXPECT_GE(hits, previous_hits);
    EXPECT_GE(generation, previous_generation);
    increases += evaluations > previous_evaluations;
    // Generation g done, g + 1 under way: its population is partly evaluated or from the cache.
    EXPECT_GE(evaluations + hits, population * generation);
    EXPECT_LE(evaluations + hits, population * (generation + 1));
    if (generation >= 1) {
      const auto& row = history.at(static_cast<std::size_t>(generation));
      EXPECT_EQ(value(s, "longjump_hypervolume"), std::stod(row.at(4)))
          << "generation " << generation << " in history.csv: " << row.at(4);
    }
    const double workers = value(s, "longjump_workers_connected");
    EXPECT_LE(workers, spec.local_workers);
    with_all_workers += workers == spec.local_workers;
    EXPECT_EQ(value(s, "longjump_workers_quarantined"), 0);
    EXPECT_EQ(value(s, "longjump_results_dropped_total", {{"reason", "unusable"}}), 0);
    EXPECT_EQ(value(s, "longjump_evaluation_failures_total"), 0);
    EXPECT_EQ(
        value(s, "longjump_run_info",
              {{"problem", "zdt1"},
               {"config_hash",
                s.metrics.family("longjump_run_info").samples.at(0).labels.at("config_hash")}}),
        1);
    previous_evaluations = evaluations;
    previous_hits = hits;
    previous_generation = generation;
  }
  EXPECT_GE(increases, 5u) << "the evaluations were not seen growing while the run went on";
  EXPECT_GT(with_all_workers, 0u) << "no scrape saw both local workers connected";

  // The end: the last generation done, and the totals of history.csv's last row.
  const Scrape& last = scrapes.back();
  ASSERT_EQ(value(last, "longjump_generation"), spec.generations)
      << "no scrape saw the run's end (the master exited too soon after it)";
  const auto& final_row = history.back();
  EXPECT_EQ(value(last, "longjump_evaluations_total"), std::stod(final_row.at(1)));
  EXPECT_EQ(value(last, "longjump_cache_hits_total"), std::stod(final_row.at(2)));
  EXPECT_EQ(value(last, "longjump_evaluations_total") + value(last, "longjump_cache_hits_total"),
            population * spec.generations);
  EXPECT_EQ(value(last, "longjump_tasks_queued"), 0);
  EXPECT_EQ(value(last, "longjump_tasks_in_flight"), 0);
  EXPECT_EQ(value(last, "longjump_hypervolume"), std::stod(final_row.at(4)));
  EXPECT_GT(std::stod(final_row.at(4)), std::stod(history.at(1).at(4)))
      << "the hypervolume did not grow: its comparisons above could not fail";
}

// docker/healthcheck.sh, the image's HEALTHCHECK (and Kubernetes' liveness probe's /healthz),
// run on a real master of this test's by its PID: healthy while it waits for workers, unhealthy
// once it is frozen (SIGSTOP stops its metrics thread too, so /healthz does not answer; the stuck
// loop's 503 is MetricsServer.HealthzAnswers503..., below), and healthy again once it goes on.
TEST_F(Metrics, TheImagesHealthcheckPassesALiveMasterAndFailsAFrozenOne) {
  RunSpec spec;
  spec.local_workers = 0;  // it waits, its loop turning, until the test stops it
  const int port = free_tcp_port();
  spec.extra = {"--metrics", "127.0.0.1:" + std::to_string(port)};
  std::string endpoint;
  auto master = start_bound_master(spec, dir() / "run", endpoint);
  ASSERT_TRUE(master->running()) << master->describe();
  const fs::path script = fs::path(LONGJUMP_SOURCE_DIR) / "docker" / "healthcheck.sh";
  int probes = 0;
  const auto probe = [&] {
    const std::string name = "probe" + std::to_string(++probes);
    auto p = start("/bin/bash", name, {script.string(), std::to_string(master->pid())});
    const ExitStatus status = p->wait(20s);
    return std::pair{status, read_file(dir() / (name + ".stdout"))};
  };

  auto [status, said] = probe();
  EXPECT_TRUE(status.ok()) << status.describe() << ": " << said;
  master->signal(SIGSTOP);
  std::tie(status, said) = probe();
  master->signal(SIGCONT);
  EXPECT_TRUE(status.exited && status.code == 1) << status.describe() << ": " << said;
  EXPECT_NE(said.find("master's metrics at 127.0.0.1:" + std::to_string(port) + " do not answer"),
            std::string::npos)
      << said;
  std::tie(status, said) = probe();
  EXPECT_TRUE(status.ok()) << status.describe() << ": " << said;
  // A PID that is not a longjump process is refused, as is a PID that is not a number.
  std::tie(status, said) = [&] {
    auto p = start("/bin/bash", "not-a-pid", {script.string(), "12x"});
    return std::pair{p->wait(20s), read_file(dir() / "not-a-pid.stdout")};
  }();
  EXPECT_TRUE(status.exited && status.code == 1) << status.describe();
  EXPECT_NE(said.find("no process 12x (allowed: a PID)"), std::string::npos) << said;

  master->signal(SIGINT);
  EXPECT_TRUE(master->wait(20s).ok()) << master->describe();
}

TEST_F(Metrics, ArchiveDoesNotDependOnMetricsOrTheLogFormat) {
  RunSpec spec;
  spec.seed = 62;
  spec.generations = 20;
  const fs::path plain = reference_run("plain", spec);
  spec.extra = {"--metrics", "127.0.0.1:0", "--log-format", "json"};
  const fs::path observed = reference_run("observed", spec);
  ASSERT_FALSE(HasFailure());
  expect_same_results(plain, observed);
}

// Clients that connect to the metrics port and send nothing (or a byte now and then) must not
// take the file descriptors the run needs for its checkpoints: with the master held to 40 open
// files (it uses 16) and 300 such connections held open, the run finishes undisturbed. Before the
// server bounded its queue, every accepted connection waited in it with its socket open, and the
// run ended at its next checkpoint with "Too many open files".
TEST_F(Metrics, ClientsThatHoldConnectionsOpenCannotTakeTheRunsFileDescriptors) {
  RunSpec spec;
  spec.seed = 64;
  spec.generations = 40;
  spec.delay_ms = 20;
  const fs::path expected = reference_run("reference", spec);
  ASSERT_FALSE(HasFailure());
  const int port = free_tcp_port();
  spec.extra = {"--metrics", "127.0.0.1:" + std::to_string(port)};
  const fs::path out = dir() / "run";
  auto master = start_master("held", spec.args(out));
  ASSERT_TRUE(wait_for_generation(*master, 1)) << master->describe();
  auto limit = start("/usr/bin/prlimit", "prlimit",
                     {"--pid", std::to_string(master->pid()), "--nofile=40:40"});
  ASSERT_TRUE(limit->wait(10s).ok()) << limit->describe();

  std::vector<int> held;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  for (int i = 0; i < 300; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    ASSERT_GE(fd, 0);
    ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);  // in progress
    held.push_back(fd);
  }
  const auto status = master->wait(120s);
  for (const int fd : held) ::close(fd);
  ASSERT_TRUE(status.ok()) << master->describe();
  expect_same_results(expected, out);
}

TEST_F(Metrics, BadAddressesAreRefusedNamingTheFlagBeforeAnythingRuns) {
  const std::vector<std::string> run = {"--preset", "zdt1", "--generations", "3"};
  for (const std::string bad : {"nonsense", "127.0.0.1:70000", "127.0.0.1:", "[::1:80"}) {
    SCOPED_TRACE(bad);
    expect_master_refused(with(run, {"--metrics", bad}),
                          {"--metrics", "\"" + bad + "\"", "0 to 65535"});
  }
  expect_master_refused(with(run, {"--metrics", "no-such-host.invalid:9555"}),
                        {"--metrics", "no-such-host.invalid", "names no address"});
}

// A port another socket listens on is refused, with or without SO_REUSEPORT on that socket
// (cpp-httplib would share a port with one that has it).
TEST_F(Metrics, PortInUseIsRefusedEvenWhenItsHolderAllowsSharing) {
  for (const bool shared : {false, true}) {
    SCOPED_TRACE(shared ? "holder with SO_REUSEPORT" : "plain holder");
    const HeldPort held(shared);
    const std::string value = "127.0.0.1:" + std::to_string(held.port());
    expect_master_refused({"--preset", "zdt1", "--generations", "3", "--metrics", value},
                          {"--metrics", value, "in use"});
  }
}

// The server alone, in this process: the board's latest snapshot at GET /metrics, 404 for any
// other path or method, and a second server on its port refused.
TEST(MetricsServer, AnswersGetMetricsWithTheLatestSnapshotAndAnythingElseWith404) {
  MetricsBoard board;
  MetricsServer server({"127.0.0.1", 0}, board);
  const std::smatch port = [&] {
    std::smatch m;
    static const std::regex url(R"(^http://127\.0\.0\.1:(\d+)/metrics$)");
    EXPECT_TRUE(std::regex_match(server.url(), m, url)) << server.url();
    return m;
  }();
  ASSERT_EQ(port.size(), 2u);
  const int bound = std::stoi(port[1].str());
  ASSERT_GT(bound, 0);
  httplib::Client client("127.0.0.1", bound);

  MetricsSnapshot snapshot;
  snapshot.evaluations = 7;
  board.publish(snapshot);
  auto response = client.Get("/metrics");
  ASSERT_TRUE(response) << httplib::to_string(response.error());
  EXPECT_EQ(response->status, 200);
  EXPECT_TRUE(response->get_header_value("Content-Type").starts_with(kContentType));
  EXPECT_EQ(prom::parse(response->body).value("longjump_evaluations_total"), 7);
  snapshot.evaluations = 8;
  board.publish(snapshot);
  response = client.Get("/metrics");
  ASSERT_TRUE(response);
  EXPECT_EQ(prom::parse(response->body).value("longjump_evaluations_total"), 8);

  for (const std::string path : {"/", "/metrics/", "/metrics/x", "/healthz/", "/other"}) {
    response = client.Get(path.c_str());
    ASSERT_TRUE(response) << path;
    EXPECT_EQ(response->status, 404) << path;
  }
  // Other methods, with a body or without one (no Content-Length, as `curl -X POST` sends).
  response = client.Post("/metrics", "x", "text/plain");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 404);
  for (const std::string method : {"POST", "PUT", "DELETE", "OPTIONS"}) {
    EXPECT_EQ(status_line(bound, method + " /metrics HTTP/1.1\r\nHost: t\r\n\r\n"),
              "HTTP/1.1 404 Not Found")
        << method;
  }
  EXPECT_EQ(status_line(bound, "HEAD /metrics HTTP/1.1\r\nHost: t\r\n\r\n"), "HTTP/1.1 200 OK");

  try {
    MetricsServer second({"127.0.0.1", bound}, board);
    ADD_FAILURE() << "a second server bound port " << bound;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--metrics"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

// GET /healthz: 200 while the board is published, 503 once it has not been for kStaleAfter (a
// loop that is stuck, whose ZeroMQ socket would still accept connections), and 200 again once
// the driver has said the loop ended (the report's re-simulations publish nothing).
TEST(MetricsServer, HealthzAnswers503OnceTheEventLoopHasNotPublishedForAMinute) {
  MetricsBoard board;
  MetricsServer server({"127.0.0.1", 0}, board);
  const int port = std::stoi(server.url().substr(server.url().rfind(':') + 1));
  httplib::Client client("127.0.0.1", port);
  const auto now = MetricsBoard::Clock::now();

  board.publish(MetricsSnapshot{}, now - std::chrono::seconds(2));
  auto response = client.Get("/healthz");
  ASSERT_TRUE(response) << httplib::to_string(response.error());
  EXPECT_EQ(response->status, 200) << response->body;
  EXPECT_TRUE(response->body.starts_with("ok: the event loop last published 2.")) << response->body;

  board.publish(MetricsSnapshot{}, now - MetricsBoard::kStaleAfter - std::chrono::seconds(15));
  response = client.Get("/healthz");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 503) << response->body;
  EXPECT_TRUE(response->body.starts_with("stuck: the event loop last published 75."))
      << response->body;
  EXPECT_EQ(status_line(port, "HEAD /healthz HTTP/1.1\r\nHost: t\r\n\r\n"),
            "HTTP/1.1 503 Service Unavailable");
  // /metrics still answers: a stuck master's last numbers are what someone debugging it wants.
  response = client.Get("/metrics");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200);

  board.finishing("writing the report");
  response = client.Get("/healthz");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200) << response->body;
  EXPECT_EQ(response->body, "ok: the run's loop has ended; writing the report\n");
}

// Clients that connect and say nothing hold the server's two threads for at most 2 s each (the
// wait for a request's first byte; cpp-httplib's default is 5 s), so a scrape or a liveness
// probe behind them is answered within about that, and so is the master's exit.
TEST(MetricsServer, ClientsThatSayNothingHoldItsThreadsForAtMostTwoSeconds) {
  MetricsBoard board;
  board.publish(MetricsSnapshot{});
  MetricsServer server({"127.0.0.1", 0}, board);
  const int port = std::stoi(server.url().substr(server.url().rfind(':') + 1));
  std::vector<int> silent;
  for (int k = 0; k < 2; ++k) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    silent.push_back(fd);
  }
  std::this_thread::sleep_for(100ms);  // both taken by the pool's threads
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10, 0);
  const auto start = std::chrono::steady_clock::now();
  const auto response = client.Get("/healthz");
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(response) << httplib::to_string(response.error());
  EXPECT_EQ(response->status, 200);
  EXPECT_LT(waited_s, 3.5) << "the silent clients held the threads longer than 2 s";
  std::printf("answered behind two silent clients after %.2f s\n", waited_s);
  for (const int fd : silent) ::close(fd);
}

}  // namespace
}  // namespace longjump::it
