// Serves the master's metrics over HTTP for Prometheus to scrape (`--metrics HOST:PORT`, off by
// default): GET /metrics answers the board's latest snapshot in the text exposition format 0.0.4
// (Content-Type: text/plain; version=0.0.4; charset=utf-8); GET /healthz answers 200 while the
// event loop publishes and 503 once it has not for MetricsBoard::kStaleAfter (a stuck master: a
// liveness probe's signal, master/metrics/board.hpp); any other path or method, 404.
//
// cpp-httplib runs the listener on a thread of its own and the requests on a pool of two; the
// event loop only ever publishes to the MetricsBoard. Choices, and why:
// - the port is bound in the constructor, so a bad or busy address is refused, naming the flag,
//   before the run starts; port 0 binds any free port, which url() (logged) tells;
// - SO_REUSEADDR but not SO_REUSEPORT, which cpp-httplib sets by default: with it, a second
//   master given the same port would bind it too, and the kernel would share the scrapes out
//   between the two masters;
// - one request per connection and 2 s to send it: a client that connects and says nothing
//   holds a pool thread no longer than that;
// - at most 8 connections wait for the two threads; then the listener waits before accepting
//   more, so slow clients leave the rest in the kernel's backlog and cannot take the process's
//   file descriptors, which the run needs for its checkpoints. (They can keep /metrics from
//   answering while they last: bind it where only the scraper reaches.)
// - SIGINT and SIGTERM are blocked in the server's threads, so they interrupt the main thread's
//   poll (common/stop_signal.hpp) rather than a thread that ignores them.
//
// Must never: touch the run, or hold the board's lock while it formats or sends.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "master/metrics/board.hpp"

namespace longjump {

struct MetricsAddress {
  std::string host;  // a name or numeric address; IPv6 without its brackets
  int port = 0;      // 0: any free port
};

/// `HOST:PORT` or `[IPV6]:PORT`, PORT from 0 to 65535. Throws ConfigError naming --metrics,
/// the value and what is allowed.
MetricsAddress parse_metrics_address(std::string_view value);

class MetricsServer {
 public:
  /// Binds `address` and starts serving `board`; throws ConfigError naming --metrics if the
  /// address cannot be listened on (no such host, port in use, not permitted).
  MetricsServer(const MetricsAddress& address, const MetricsBoard& board);
  ~MetricsServer();  // stops serving and joins the threads
  MetricsServer(const MetricsServer&) = delete;
  MetricsServer& operator=(const MetricsServer&) = delete;

  /// http://HOST:PORT/metrics, with the port actually bound.
  const std::string& url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `--metrics VALUE`: parses, binds and serves, and logs the URL (the port may have been 0).
std::unique_ptr<MetricsServer> start_metrics_server(std::string_view value,
                                                    const MetricsBoard& board);

}  // namespace longjump
