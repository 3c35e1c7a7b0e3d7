#include "master/report/resimulate.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <thread>

#include "master/report/run_record.hpp"

extern char** environ;

namespace longjump::report {
namespace {

namespace fs = std::filesystem;

// Starts one simulate process with stdout and stderr in out/simulate.log; 0 if it cannot start.
pid_t start(const fs::path& binary, const fs::path& config, const SimulationJob& job,
            std::string& error) {
  std::error_code ec;
  fs::remove_all(job.out_dir, ec);
  fs::create_directories(job.out_dir);
  std::ofstream(job.out_dir / "genome.hex") << job.genome_hex << "\n";
  std::vector<std::string> args = {binary.string(), "simulate",
                                   "--config",      config.string(),
                                   "--genome",      (job.out_dir / "genome.hex").string(),
                                   "--out",         job.out_dir.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (job.out_dir / "simulate.log").string();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // The child follows this process (worker/main.cpp): a master killed during its report leaves no
  // simulation writing into the directories the next report empties and fills again.
  std::vector<std::string> env_strings = {"LONGJUMP_EXIT_WITH_PARENT=" + std::to_string(getpid())};
  for (char** e = environ; *e != nullptr; ++e) {
    if (!std::string_view(*e).starts_with("LONGJUMP_EXIT_WITH_PARENT=")) env_strings.push_back(*e);
  }
  std::vector<char*> env;
  for (auto& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = "cannot start " + binary.string() + ": " + std::strerror(rc);
    return 0;
  }
  return pid;
}

// The file's text, or empty if it cannot be read (a log the child never wrote).
std::string text_or_empty(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::vector<SimulationResult> run_simulations(const fs::path& worker_binary,
                                              const fs::path& config_file,
                                              const std::vector<SimulationJob>& jobs,
                                              unsigned parallel, const std::atomic<bool>* stop) {
  std::vector<SimulationResult> results(jobs.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    if (stop != nullptr && stop->load()) {
      for (const auto& [pid, job] : running) ::kill(pid, SIGKILL);
      for (const auto& [pid, job] : running) {
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
      }
      throw ReportError("interrupted by a signal before every selected solution was simulated");
    }
    while (next < jobs.size() && running.size() < std::max(1u, parallel)) {
      std::string error;
      if (const pid_t pid = start(worker_binary, config_file, jobs[next], error); pid != 0) {
        running[pid] = next;
      } else {
        results[next].log = error;
      }
      ++next;
    }
    // Each child is waited for by its pid: waitpid(-1) could reap a process someone else in
    // this master started (a local worker) and owns.
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = waitpid(it->first, &status, WNOHANG);
      if (done == 0 || (done < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      SimulationResult& r = results[it->second];
      r.ran = done == it->first && WIFEXITED(status);
      r.exit_code = r.ran ? WEXITSTATUS(status) : -1;
      r.log = text_or_empty(jobs[it->second].out_dir / "simulate.log");
      if (done == it->first && WIFSIGNALED(status))
        r.log += "\nkilled by signal " + std::to_string(WTERMSIG(status));
      it = running.erase(it);
      reaped = true;
    }
    if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return results;
}

}  // namespace longjump::report
