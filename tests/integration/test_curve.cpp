// CURVE (README "Security"): a master with a key and an allow-list serves the workers whose keys
// it holds, with the results of an unencrypted run; a worker with an unknown key or none gets no
// task, and the master logs it, a flood of strangers in a few lines; a key added to the allow-list
// while the master runs lets its worker in, a removed one no new connection; the local workers of a
// CURVE master need no key files; a --bind beyond loopback needs CURVE or --insecure; bad key
// flags are refused naming the flag, the value and what is allowed.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <regex>
#include <thread>
#include <zmq.hpp>

#include "common/curve_keys.hpp"
#include "tests/integration/harness.hpp"

namespace longjump::it {
namespace {

class Curve : public IntegrationTest {
 protected:
  void SetUp() override {
    IntegrationTest::SetUp();
    fs::create_directories(authorized());
    master_keys_ = keygen("master");
  }

  fs::path authorized() const { return dir() / "authorized"; }

  // The real `longjump-master keygen DIR/keys/<name>`; returns the directory.
  fs::path keygen(const std::string& name) {
    const fs::path keys = dir() / "keys" / name;
    auto p = start(master_binary(), "keygen-" + name, {"keygen", keys.string()});
    EXPECT_TRUE(p->wait(20s).ok()) << p->describe();
    return keys;
  }
  static std::string public_key(const fs::path& keys) {
    return read_public_key_file(keys / kPublicKeyFileName, "(test)");
  }
  // Copies a worker's public.key into the allow-list as NAME.key, as the README says to.
  void authorize(const fs::path& keys, const std::string& name) const {
    fs::copy_file(keys / kPublicKeyFileName, authorized() / (name + ".key"));
  }

  // keygen, then the public key copied into the allow-list as NAME.key.
  fs::path authorized_worker(const std::string& name) {
    const fs::path keys = keygen(name);
    authorize(keys, name);
    return keys;
  }
  fs::path out() const { return dir() / "run"; }
  // The master of `spec` on a free loopback port (`endpoint`), its run in out().
  std::unique_ptr<Process> start_run(const RunSpec& spec, std::string& endpoint) {
    return start_bound_master(spec, out(), endpoint);
  }

  // A small zdt1 run that waits for remote workers, the master with CURVE.
  RunSpec curve_spec(unsigned long long seed) const {
    RunSpec spec;
    spec.seed = seed;
    spec.generations = 10;
    spec.local_workers = 0;
    spec.extra = {"--curve-secret-key", (master_keys_ / kSecretKeyFileName).string(),
                  "--curve-authorized", authorized().string()};
    return spec;
  }
  // The same run without CURVE, on local workers: the results CURVE must not change.
  fs::path reference(RunSpec spec) {
    spec.extra.clear();
    spec.local_workers = 2;
    return reference_run("reference", spec);
  }

  // A worker with the key pair in `keys`, or none; it dies with this test process.
  std::unique_ptr<Process> start_worker(const std::string& name, const std::string& endpoint,
                                        const std::optional<fs::path>& keys) {
    std::vector<std::string> args = {"--connect", endpoint, "--slots", "2"};
    if (keys) {
      args.insert(args.end(), {"--curve-server-key", (master_keys_ / kPublicKeyFileName).string(),
                               "--curve-secret-key", (*keys / kSecretKeyFileName).string()});
    }
    return start(worker_binary(), name, args,
                 {"LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(::getpid())});
  }

  // Waits (bounded) until `text` is in the process's stderr.
  static bool wait_for_log(Process& process, const std::string& text,
                           std::chrono::milliseconds timeout = 20s) {
    return wait_until([&] { return process.stderr_text().find(text) != std::string::npos; },
                      timeout);
  }
  static std::size_t count(const std::string& text, const std::string& needle) {
    std::size_t n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  }
  // A worker that never got in: SIGTERM ends it cleanly; it never joined.
  static void expect_never_joined(Process& worker) {
    worker.signal(SIGTERM);
    EXPECT_TRUE(worker.wait(20s).ok()) << worker.describe();
    EXPECT_NE(worker.stderr_text().find("refused the handshake"), std::string::npos)
        << worker.describe();
    EXPECT_EQ(worker.stderr_text().find("joined master"), std::string::npos) << worker.describe();
  }

  fs::path master_keys_;
};

TEST_F(Curve, AnAuthorizedWorkerServesTheRunWithTheResultsOfAnUnencryptedOne) {
  const RunSpec spec = curve_spec(51);
  const fs::path expected = reference(spec);
  const fs::path worker_keys = authorized_worker("worker");

  std::string endpoint;
  auto master = start_run(spec, endpoint);
  ASSERT_FALSE(HasFailure());
  auto worker = start_worker("worker", endpoint, worker_keys);
  ASSERT_TRUE(master->wait(60s).ok()) << master->describe() << worker->describe();
  EXPECT_TRUE(worker->wait(20s).ok()) << worker->describe();

  const std::string log = master->stderr_text();
  EXPECT_NE(log.find("CURVE: this endpoint is encrypted; 1 worker keys are authorized"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("CURVE: let in a worker at 127.0.0.1 with key " + public_key(worker_keys) +
                     " (worker.key)"),
            std::string::npos)
      << log;
  EXPECT_EQ(service_counter(log, "workers joined").value_or(0), 1u) << log;
  expect_same_results(expected, out());
}

TEST_F(Curve, TheLocalWorkersOfACurveMasterNeedNoKeyFiles) {
  RunSpec spec = curve_spec(52);
  spec.local_workers = 2;  // on the default loopback endpoint, itself CURVE now
  const fs::path expected = reference(spec);
  auto master = run_master("run", spec.args(out()));
  ASSERT_TRUE(master->status().ok()) << master->describe();
  const std::string log = master->stderr_text();
  EXPECT_NE(log.find("0 worker keys are authorized in " + authorized().string() +
                     ", and the local workers' key"),
            std::string::npos)
      << log;
  EXPECT_GE(service_counter(log, "workers joined").value_or(0), 2u) << log;
  EXPECT_TRUE(fs::is_empty(authorized()));
  expect_same_results(expected, out());
}

TEST_F(Curve, WorkersWithAnUnknownKeyOrNoneGetNoTaskAndTheMasterLogsThem) {
  const RunSpec spec = curve_spec(53);
  const fs::path expected = reference(spec);
  const fs::path stranger_keys = keygen("stranger");  // made, never authorized
  const fs::path worker_keys = authorized_worker("worker");

  std::string endpoint;
  auto master = start_run(spec, endpoint);
  ASSERT_FALSE(HasFailure());
  auto stranger = start_worker("stranger", endpoint, stranger_keys);
  auto keyless = start_worker("keyless", endpoint, std::nullopt);
  EXPECT_TRUE(wait_for_log(*master, "refused a worker at 127.0.0.1: its CURVE public key " +
                                        public_key(stranger_keys) +
                                        " is not in --curve-authorized " + authorized().string()))
      << master->describe();
  EXPECT_TRUE(wait_for_log(*master, "it connected to " + endpoint + " without CURVE"))
      << master->describe();
  EXPECT_TRUE(wait_for_log(*stranger, "does not allow this worker's CURVE key"))
      << stranger->describe();
  // Either the master's mechanism (a mismatch) or its closing the connection first (a broken
  // pipe) tells the keyless worker; which comes first is a race (worker_service.cpp).
  EXPECT_TRUE(
      wait_for_log(*keyless, "give this worker --curve-server-key (the master's public.key)"))
      << keyless->describe();
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(last_generation(master->stdout_text()), 0u) << "a refused worker got tasks";

  auto worker = start_worker("worker", endpoint, worker_keys);
  ASSERT_TRUE(master->wait(60s).ok()) << master->describe();
  EXPECT_TRUE(worker->wait(20s).ok()) << worker->describe();
  expect_never_joined(*stranger);
  expect_never_joined(*keyless);
  EXPECT_EQ(service_counter(master->stderr_text(), "workers joined").value_or(0), 1u)
      << master->describe();
  expect_same_results(expected, out());
}

// A stranger may connect as often as it likes, each time with a new key: the log gets a few
// lines and a count, not a line each.
TEST_F(Curve, AFloodOfStrangersCostsAFewLogLines) {
  const RunSpec spec = curve_spec(54);
  const fs::path worker_keys = authorized_worker("worker");
  std::string endpoint;
  auto master = start_run(spec, endpoint);
  ASSERT_FALSE(HasFailure());

  constexpr int kStrangers = 200;
  {
    zmq::context_t context;
    std::vector<zmq::socket_t> sockets;
    const std::string server = public_key(master_keys_);
    for (int i = 0; i < kStrangers; ++i) {
      const CurveKeyPair keys = generate_key_pair();
      sockets.emplace_back(context, zmq::socket_type::dealer);
      sockets.back().set(zmq::sockopt::linger, 0);
      sockets.back().set(zmq::sockopt::curve_serverkey, server);
      sockets.back().set(zmq::sockopt::curve_publickey, keys.public_z85);
      sockets.back().set(zmq::sockopt::curve_secretkey, keys.secret_z85);
      sockets.back().connect(endpoint);
    }
    ASSERT_TRUE(wait_for_log(*master, "refused a worker at")) << master->describe();
    std::this_thread::sleep_for(3s);
  }
  auto worker = start_worker("worker", endpoint, worker_keys);
  ASSERT_TRUE(master->wait(60s).ok()) << master->describe();
  const std::string log = master->stderr_text();
  EXPECT_LE(count(log, "refused a worker at"), 5u) << log;
  // The rest are counted, and the count is logged when the master ends (or every minute).
  std::smatch summary;
  ASSERT_TRUE(std::regex_search(log, summary,
                                std::regex(R"(refused (\d+) more worker handshakes from (\d+) )")))
      << log;
  EXPECT_GE(std::stoi(summary[1].str()), kStrangers - 5) << log;
  EXPECT_EQ(service_counter(log, "workers joined").value_or(0), 1u) << log;
}

TEST_F(Curve, AKeyAddedWhileTheMasterRunsLetsItsWorkerIn) {
  const RunSpec spec = curve_spec(55);
  const fs::path expected = reference(spec);
  const fs::path worker_keys = keygen("late");
  std::string endpoint;
  auto master = start_run(spec, endpoint);
  ASSERT_FALSE(HasFailure());
  auto worker = start_worker("late", endpoint, worker_keys);
  ASSERT_TRUE(wait_for_log(*master, "its CURVE public key " + public_key(worker_keys)))
      << master->describe();
  ASSERT_TRUE(wait_for_log(*worker, "refused the handshake")) << worker->describe();

  authorize(worker_keys, "late");  // neither the master nor the worker is restarted
  ASSERT_TRUE(master->wait(60s).ok()) << master->describe() << worker->describe();
  EXPECT_TRUE(worker->wait(20s).ok()) << worker->describe();
  EXPECT_NE(master->stderr_text().find("let in a worker at 127.0.0.1 with key " +
                                       public_key(worker_keys) + " (late.key)"),
            std::string::npos)
      << master->describe();
  EXPECT_NE(worker->stderr_text().find("joined master"), std::string::npos) << worker->describe();
  expect_same_results(expected, out());
}

TEST_F(Curve, ARemovedKeyLetsNoNewConnectionIn) {
  RunSpec spec = curve_spec(56);
  spec.generations = 30;
  spec.delay_ms = 10;  // about 3 s with one worker: time to remove the key and try again
  // The first worker must keep its one connection: on a loaded machine a stall of a few seconds
  // would otherwise end it by the heartbeats, and its reconnection would be refused, rightly.
  const fs::path patient = dir() / "patient.textproto";
  write_file(patient, "service { heartbeat_liveness: 30 }\n");
  spec.extra.insert(spec.extra.end(), {"--config", patient.string()});
  const fs::path worker_keys = authorized_worker("worker");
  std::string endpoint;
  auto master = start_run(spec, endpoint);
  ASSERT_FALSE(HasFailure());
  auto first = start_worker("first", endpoint, worker_keys);
  ASSERT_TRUE(wait_for_generation(*master, 1)) << master->describe();

  fs::remove(authorized() / "worker.key");
  auto second = start_worker("second", endpoint, worker_keys);  // the same key, a new connection
  EXPECT_TRUE(wait_for_log(
      *master, "its CURVE public key " + public_key(worker_keys) + " is not in --curve-authorized"))
      << master->describe();
  // The connection made before the removal goes on (ZAP is asked at the handshake).
  ASSERT_TRUE(master->wait(60s).ok()) << master->describe();
  EXPECT_TRUE(first->wait(20s).ok()) << first->describe();
  expect_never_joined(*second);
  EXPECT_EQ(service_counter(master->stderr_text(), "workers joined").value_or(0), 1u)
      << master->describe();
}

TEST_F(Curve, ABindBeyondLoopbackNeedsCurveOrInsecure) {
  const std::string endpoint = "tcp://0.0.0.0:" + std::to_string(free_tcp_port());
  RunSpec spec;
  spec.generations = 5;
  spec.local_workers = 1;
  spec.extra = {"--bind", endpoint};
  const fs::path refused_out = dir() / "refused";
  auto refused = run_master("refused", spec.args(refused_out), 20s);
  EXPECT_EQ(refused->status().code, 2) << refused->describe();
  for (const std::string& needle : {"--bind " + endpoint, std::string("--insecure"),
                                    std::string("--curve-secret-key FILE --curve-authorized DIR")})
    EXPECT_NE(refused->stderr_text().find(needle), std::string::npos)
        << "stderr does not name \"" << needle << "\": " << refused->describe();
  EXPECT_FALSE(fs::exists(refused_out));

  spec.extra.push_back("--insecure");
  auto allowed = run_master("insecure", spec.args(dir() / "insecure"), 60s);
  EXPECT_TRUE(allowed->status().ok()) << allowed->describe();
  EXPECT_NE(allowed->stderr_text().find("master listening on " + endpoint), std::string::npos)
      << allowed->describe();

  // With CURVE it needs no --insecure (and its local workers their in-memory key).
  RunSpec curve = curve_spec(57);
  curve.local_workers = 1;
  curve.generations = 5;
  curve.extra.insert(curve.extra.end(), {"--bind", endpoint});
  auto encrypted = run_master("curve", curve.args(dir() / "curve"), 60s);
  EXPECT_TRUE(encrypted->status().ok()) << encrypted->describe();
}

TEST_F(Curve, BadKeyFlagsAreRefusedNamingTheFlagTheValueAndWhatIsAllowed) {
  const std::string secret = (master_keys_ / kSecretKeyFileName).string();
  const std::string missing = (dir() / "missing.key").string();
  const fs::path malformed = dir() / "malformed.key";
  write_file(malformed, "curve\n    secret-key = \"tooshort\"\n");
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"--curve-secret-key", secret}, {"--curve-secret-key FILE needs --curve-authorized DIR"}},
      {{"--curve-authorized", authorized().string()},
       {"--curve-authorized DIR needs --curve-secret-key FILE"}},
      {{"--curve-secret-key", missing, "--curve-authorized", authorized().string()},
       {"--curve-secret-key " + missing, "no such file", "allowed:"}},
      {{"--curve-secret-key", malformed.string(), "--curve-authorized", authorized().string()},
       {"--curve-secret-key " + malformed.string(), "8 characters, not 40", "allowed:"}},
      {{"--curve-secret-key", secret, "--curve-authorized", missing},
       {"--curve-authorized " + missing, "no such directory"}},
      {{"--curve-secret-key", secret, "--curve-authorized", authorized().string(), "--insecure"},
       {"--insecure with --curve-secret-key"}},
  };
  for (const auto& [flags, needles] : cases) {
    RunSpec spec;
    spec.generations = 5;
    spec.extra = flags;
    const fs::path refused_out = dir() / "out";
    auto master = run_master("refused", spec.args(refused_out), 20s);
    EXPECT_EQ(master->status().code, 2) << master->describe();
    for (const auto& needle : needles)
      EXPECT_NE(master->stderr_text().find(needle), std::string::npos)
          << "stderr does not name \"" << needle << "\": " << master->describe();
    EXPECT_FALSE(fs::exists(refused_out)) << master->describe();
  }

  const std::string master_public = (master_keys_ / kPublicKeyFileName).string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> worker_cases = {
      {{"--curve-server-key", master_public},
       "--curve-server-key FILE needs --curve-secret-key FILE"},
      {{"--curve-server-key", master_public, "--curve-secret-key", master_public},
       "--curve-secret-key " + master_public + " holds no secret-key"},
      {{"--curve-server-key", secret, "--curve-secret-key", secret},
       "--curve-server-key " + secret + " holds a secret key"},
  };
  for (const auto& [flags, needle] : worker_cases) {
    std::vector<std::string> args = {"--connect", "tcp://127.0.0.1:1"};
    args.insert(args.end(), flags.begin(), flags.end());
    auto worker = start(worker_binary(), "worker", args);
    EXPECT_EQ(worker->wait(20s).code, 2) << worker->describe();
    EXPECT_NE(worker->stderr_text().find(needle), std::string::npos)
        << "stderr does not name \"" << needle << "\": " << worker->describe();
  }
}

TEST_F(Curve, KeygenWritesAnOwnerOnlySecretAndNeverOverwritesIt) {
  const fs::path secret = master_keys_ / kSecretKeyFileName;
  struct stat st {};
  ASSERT_EQ(::stat(secret.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777u, 0600u);
  const std::string before = read_file(secret);
  auto again = start(master_binary(), "keygen-again", {"keygen", master_keys_.string()});
  EXPECT_EQ(again->wait(20s).code, 2) << again->describe();
  EXPECT_NE(again->stderr_text().find("already exists; keygen never overwrites a key"),
            std::string::npos)
      << again->describe();
  EXPECT_EQ(read_file(secret), before);
  const std::string printed = read_file(dir() / "keygen-master.stdout");
  EXPECT_NE(printed.find(public_key(master_keys_)), std::string::npos) << printed;
  EXPECT_EQ(printed.find(read_secret_key_file(secret, "(test)").secret_z85), std::string::npos)
      << "keygen printed the secret key";
}

}  // namespace
}  // namespace longjump::it
