#include "master/local_workers.hpp"

#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace longjump {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kYoungDeath = std::chrono::seconds(5);
constexpr auto kMaxRestartBackoff = std::chrono::milliseconds(30000);

}  // namespace

std::filesystem::path sibling_worker_binary() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot locate this executable: " + ec.message());
  return self.parent_path() / "longjump-worker";
}

LocalWorkerPool::LocalWorkerPool(std::filesystem::path worker_binary, std::string endpoint,
                                 unsigned count, std::vector<std::string> extra_args,
                                 std::vector<std::string> extra_env)
    : binary_(std::move(worker_binary)),
      endpoint_(std::move(endpoint)),
      extra_args_(std::move(extra_args)),
      extra_env_(std::move(extra_env)) {
  // The child follows this process: it exits when the master dies (see worker/main.cpp).
  extra_env_.push_back("LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(getpid()));
  if (access(binary_.c_str(), X_OK) != 0) {
    throw std::runtime_error("local workers need " + binary_.string() +
                             ", which is missing or not executable");
  }
  for (unsigned i = 0; i < count; ++i) {
    pids_.push_back(spawn_one());
    started_.push_back(Clock::now());
  }
}

LocalWorkerPool::~LocalWorkerPool() {
  stop(std::chrono::milliseconds(2000));
}

pid_t LocalWorkerPool::spawn_one() {
  std::vector<std::string> args = {binary_.string(), "--connect", endpoint_};
  args.insert(args.end(), extra_args_.begin(), extra_args_.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  // This process's environment, with extra_env_'s variables replaced.
  const auto set_here = [&](const char* entry) {
    for (const auto& extra : extra_env_) {
      const std::size_t name_end = extra.find('=') + 1;
      if (std::strncmp(entry, extra.c_str(), name_end) == 0) return true;
    }
    return false;
  };
  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) {
    if (!set_here(*e)) env_storage.emplace_back(*e);
  }
  env_storage.insert(env_storage.end(), extra_env_.begin(), extra_env_.end());
  std::vector<char*> envp;
  for (auto& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);

  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary_.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (rc != 0)
    throw std::runtime_error("cannot start " + binary_.string() + ": " + std::strerror(rc));
  return pid;
}

void LocalWorkerPool::supervise() {
  const auto now = Clock::now();
  for (std::size_t i = 0; i < pids_.size(); ++i) {
    if (pids_[i] != 0) {
      int status = 0;
      const pid_t done = waitpid(pids_[i], &status, WNOHANG);
      if (done != pids_[i]) continue;
      const bool young = now - started_[i] < kYoungDeath;
      spdlog::warn("local worker pid {} {} {}; restarting it", pids_[i],
                   WIFSIGNALED(status) ? "killed by signal" : "exited with",
                   WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
      restart_backoff_ = young ? std::min(restart_backoff_ * 2, kMaxRestartBackoff)
                               : std::chrono::milliseconds(100);
      next_restart_allowed_ = now + (young ? restart_backoff_ : std::chrono::milliseconds(0));
      pids_[i] = 0;
    }
    if (pids_[i] == 0 && now >= next_restart_allowed_) {
      // A restart that fails (no process or memory to spare for a moment, the binary replaced
      // under the run) is tried again later: the run goes on with the workers it has.
      try {
        pids_[i] = spawn_one();
        started_[i] = now;
        ++restarts_;
      } catch (const std::exception& e) {
        restart_backoff_ = std::min(restart_backoff_ * 2, kMaxRestartBackoff);
        next_restart_allowed_ = now + restart_backoff_;
        spdlog::warn("{}; trying again in {} ms", e.what(), restart_backoff_.count());
      }
    }
  }
}

void LocalWorkerPool::stop(std::chrono::milliseconds grace) {
  for (const pid_t pid : pids_) {
    if (pid != 0) kill(pid, SIGTERM);
  }
  const auto deadline = Clock::now() + grace;
  for (pid_t& pid : pids_) {
    while (pid != 0) {
      int status = 0;
      const pid_t done = waitpid(pid, &status, WNOHANG);
      if (done == pid || (done < 0 && errno == ECHILD)) {
        pid = 0;
      } else if (Clock::now() >= deadline) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        pid = 0;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
}

}  // namespace longjump
