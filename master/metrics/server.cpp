#include "master/metrics/server.hpp"

#include <fmt/format.h>
#include <httplib.h>
#include <netdb.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "common/config.hpp"

namespace longjump {
namespace {

constexpr int kMaxPort = 65535;
constexpr const char* kContentType = "text/plain; version=0.0.4; charset=utf-8";

std::string allowed_text() {
  return "allowed: HOST:PORT, the address to listen on and a port from 0 to " +
         std::to_string(kMaxPort) +
         ", 0 for any free one: e.g. 127.0.0.1:9555, 0.0.0.0:9555, [::1]:9555";
}

// GET /healthz's body: one line saying why it is (un)healthy, for a person reading a probe's log.
std::string healthz_text(const BoardHealth& h) {
  if (!h.finishing.empty()) return "ok: the run's loop has ended; " + h.finishing + "\n";
  const std::string age = fmt::format("{:.1f} s ago", h.age_s);
  if (h.healthy) return "ok: the event loop last published " + age + "\n";
  return fmt::format(
      "stuck: the event loop last published {} (healthy: within {} s); its ZeroMQ socket may "
      "still accept connections\n",
      age, MetricsBoard::kStaleAfter.count());
}

[[noreturn]] void refuse(std::string_view value, const std::string& why) {
  throw ConfigError("--metrics \"" + std::string(value) + "\" " + why + " (" + allowed_text() +
                    ")");
}

// Blocks SIGINT and SIGTERM in this thread for its lifetime, so that threads started meanwhile
// inherit the block; restores the mask at the end.
class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t previous_;
};

// cpp-httplib's pool with a bound on the connections waiting for a thread. Its own ThreadPool
// queues every accepted connection, each an open socket, without limit: clients that connect
// and send slowly hold both threads while each further connection waits in the queue, until the
// process has no file descriptor left and the run cannot write its checkpoint. Here a full queue
// makes the listener wait before it accepts more, so further connections wait in the kernel's
// listen backlog, which costs the process nothing; the server holds at most kThreads + kPending
// + 1 sockets. Once the server is stopping the queue takes what the listener still hands it
// (one connection at most), so that the listener can see the stop and end.
class BoundedPool final : public httplib::TaskQueue {
 public:
  static constexpr std::size_t kThreads = 2, kPending = 8;

  BoundedPool() {
    for (std::size_t i = 0; i < kThreads; ++i) threads_.emplace_back([this] { work(); });
  }
  ~BoundedPool() override = default;

  void enqueue(std::function<void()> fn) override {
    std::unique_lock lock(mutex_);
    room_.wait(lock, [&] { return jobs_.size() < kPending || stopping_ || shutdown_; });
    jobs_.push_back(std::move(fn));
    ready_.notify_one();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      shutdown_ = true;
    }
    ready_.notify_all();
    for (auto& t : threads_) t.join();
  }

  /// Lets a waiting listener go on, so that it sees the server's stop.
  void stopping() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    room_.notify_all();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return !jobs_.empty() || shutdown_; });
        if (jobs_.empty()) return;  // shut down, and nothing left to close
        fn = std::move(jobs_.front());
        jobs_.pop_front();
      }
      room_.notify_one();
      fn();  // serves the connection and closes its socket
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  bool stopping_ = false, shutdown_ = false;
};

// What cpp-httplib owns and deletes after listening: the pool itself is shared with the server's
// destructor, which must reach it to let the listener go.
class SharedPool final : public httplib::TaskQueue {
 public:
  explicit SharedPool(std::shared_ptr<BoundedPool> pool) : pool_(std::move(pool)) {}
  void enqueue(std::function<void()> fn) override { pool_->enqueue(std::move(fn)); }
  void shutdown() override { pool_->shutdown(); }

 private:
  std::shared_ptr<BoundedPool> pool_;
};

// HOST:PORT, an IPv6 host in brackets.
std::string host_port(const std::string& host, int port) {
  return (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
         std::to_string(port);
}

}  // namespace

MetricsAddress parse_metrics_address(std::string_view value) {
  const std::size_t colon = value.rfind(':');
  if (colon == std::string_view::npos) refuse(value, "has no :PORT");
  std::string_view host = value.substr(0, colon);
  const std::string_view port = value.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string_view::npos) {
    refuse(value, "is ambiguous: write an IPv6 address in brackets");
  }
  if (host.empty()) refuse(value, "has no HOST");
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != port.npos) {
    refuse(value, "has no port number after its last colon");
  }
  const int number = std::stoi(std::string(port));
  if (number > kMaxPort) refuse(value, "has port " + std::string(port) + ", out of range");
  return {std::string(host), number};
}

struct MetricsServer::Impl {
  httplib::Server http;
  std::string url;
  std::thread listener;
  std::atomic<bool> listener_done{false};
  std::mutex pool_mutex;
  std::shared_ptr<BoundedPool> pool;  // made on the listener's thread, its signals blocked
};

MetricsServer::MetricsServer(const MetricsAddress& address, const MetricsBoard& board)
    : impl_(std::make_unique<Impl>()) {
  const std::string value = host_port(address.host, address.port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(address.host.c_str(), nullptr, &hints, &found); rc != 0) {
    refuse(value, std::string("names no address of this host: ") + gai_strerror(rc));
  }
  freeaddrinfo(found);

  httplib::Server& http = impl_->http;
  http.set_socket_options([](socket_t socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // The wait for a request's first byte is the keep-alive timeout (5 s by default), the read
  // timeout only what follows it: both 2 s.
  http.set_keep_alive_max_count(1);
  http.set_keep_alive_timeout(2);
  http.set_read_timeout(2, 0);
  http.new_task_queue = [impl = impl_.get()] {
    auto pool = std::make_shared<BoundedPool>();
    const std::lock_guard lock(impl->pool_mutex);
    impl->pool = pool;
    return new SharedPool(std::move(pool));
  };
  // Anything but GET (or HEAD) of /metrics or /healthz is answered 404 before cpp-httplib reads
  // a body: it would answer a POST without Content-Length 400, and a POST with one after reading
  // it.
  http.set_pre_routing_handler([](const httplib::Request& request, httplib::Response& response) {
    if ((request.method == "GET" || request.method == "HEAD") &&
        (request.path == "/metrics" || request.path == "/healthz"))
      return httplib::Server::HandlerResponse::Unhandled;
    response.status = 404;
    response.set_content("not found: this server answers GET /metrics and GET /healthz only\n",
                         "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  http.Get("/metrics", [&board](const httplib::Request&, httplib::Response& response) {
    response.set_content(exposition_text(board.read()), kContentType);
  });
  http.Get("/healthz", [&board](const httplib::Request&, httplib::Response& response) {
    const BoardHealth health = board.health();
    response.status = health.healthy ? 200 : 503;
    response.set_content(healthz_text(health), "text/plain; charset=utf-8");
  });

  errno = 0;
  int port = address.port;
  if (address.port == 0) {
    port = http.bind_to_any_port(address.host);
  } else if (!http.bind_to_port(address.host, address.port)) {
    port = -1;
  }
  if (port < 0) {
    refuse(value, std::string("cannot be listened on: ") +
                      (errno != 0 ? std::strerror(errno) : "bind failed"));
  }
  impl_->url = "http://" + host_port(address.host, port) + "/metrics";
  const SignalsBlocked blocked;
  impl_->listener = std::thread([impl = impl_.get()] {
    impl->http.listen_after_bind();
    impl->listener_done = true;
  });
}

MetricsServer::~MetricsServer() {
  // stop() does nothing until the listener runs: wait for it to start (or to have given up).
  while (!impl_->http.is_running() && !impl_->listener_done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  {
    const std::lock_guard lock(impl_->pool_mutex);
    if (impl_->pool) impl_->pool->stopping();
  }
  impl_->http.stop();
  impl_->listener.join();
}

const std::string& MetricsServer::url() const {
  return impl_->url;
}

std::unique_ptr<MetricsServer> start_metrics_server(std::string_view value,
                                                    const MetricsBoard& board) {
  auto server = std::make_unique<MetricsServer>(parse_metrics_address(value), board);
  spdlog::info("metrics at {}", server->url());
  return server;
}

}  // namespace longjump
