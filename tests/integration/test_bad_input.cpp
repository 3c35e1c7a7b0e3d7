// docs/design.md §8: bad flags, bad config values, a run directory in use and corrupt checkpoints
// are refused with one clear message naming what is wrong, and nothing already written is lost.
#include <signal.h>

#include <algorithm>

#include "tests/integration/harness.hpp"

namespace longjump::it {
namespace {

class BadInput : public IntegrationTest {
 protected:
  void expect_refused(std::vector<std::string> args, const std::vector<std::string>& needles) {
    expect_master_refused(std::move(args), needles);
  }

  // Resumes the run in `out` with `resume` (plus --resume), expects a non-zero exit, every
  // `needles` in stderr, and every file in `out` left as it was.
  void expect_resume_refused(const fs::path& out, RunSpec resume,
                             const std::vector<std::string>& needles) {
    const auto before = snapshot_tree(out);
    resume.extra = {"--resume"};
    auto resumed = run_master("resumed", resume.args(out), 20s);
    ASSERT_TRUE(resumed->status().exited) << resumed->describe();
    EXPECT_NE(resumed->status().code, 0) << resumed->describe();
    for (const auto& needle : needles) {
      EXPECT_NE(resumed->stderr_text().find(needle), std::string::npos)
          << "stderr does not name \"" << needle << "\": " << resumed->describe();
    }
    EXPECT_TRUE(snapshot_tree(out) == before) << "a refused resume changed files in " << out;
  }

  static void flip_a_byte(const fs::path& file) {
    std::string bytes = read_file(file);
    ASSERT_GT(bytes.size(), 64u) << file;
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5A);
    write_file(file, bytes);
  }

  static std::vector<fs::path> checkpoints_newest_first(const fs::path& out) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(out / "checkpoints")) {
      if (e.path().extension() == ".ckpt") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end(), std::greater<>());
    return files;
  }

  // An interrupted run (SIGINT at generation >= 5 of 60) in DIR/run.
  fs::path interrupted_run(const RunSpec& spec) {
    const fs::path out = dir() / "run";
    auto master = start_and_signal("interrupted", out, spec, 5, SIGINT);
    EXPECT_TRUE(master->wait(20s).ok()) << master->describe();
    EXPECT_NE(master->stdout_text().find("resume with"), std::string::npos) << master->describe();
    return out;
  }

  static RunSpec slow_spec(unsigned long long seed) {
    RunSpec spec;
    spec.seed = seed;
    spec.generations = 60;
    spec.delay_ms = 5;
    return spec;
  }
};

std::vector<std::string> zdt1_small() {
  return {"--preset", "zdt1", "--population", "20", "--generations", "10"};
}

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST_F(BadInput, UnknownFlagIsRefused) {
  expect_refused(plus(zdt1_small(), {"--no-such-flag"}), {"--no-such-flag"});
}

TEST_F(BadInput, PopulationZeroIsRefused) {
  expect_refused({"--preset", "zdt1", "--generations", "10", "--population", "0"},
                 {"population", "= 0", "allowed"});
}

// The largest population allowed (100000, archive as large) would need about 480 GB for SPEA2's
// selection: refused before any evaluation, naming the sizes and the memory, not a bad_alloc
// after the first generation (every resume the same).
TEST_F(BadInput, APopulationWhoseSelectionDoesNotFitInMemoryIsRefusedBeforeItRuns) {
  expect_refused({"--preset", "zdt1", "--generations", "2", "--population", "100000"},
                 {"population 100000 + archive_size 100000", "SPEA2's selection", "480.0 GB",
                  "lower population or archive_size"});
}

// The same under an address-space limit (ulimit -v; prlimit --as here) of 4 GB on a machine with
// more: population 10000 (archive as large) needs 20000^2 x 12 bytes = 4.8 GB, refused naming the
// limit, before the bad_alloc it would meet.
TEST_F(BadInput, ASelectionLargerThanTheAddressSpaceLimitIsRefusedNamingTheLimit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no program of this "
                  "build starts under ulimit -v";
#endif
  const fs::path out = dir() / "out";
  auto master =
      start("/usr/bin/prlimit", "limited",
            {"--as=4000000000", master_binary().string(), "--preset", "zdt1", "--generations", "2",
             "--population", "10000", "--out", out.string(), "--local-workers", "1"});
  master->wait(20s);
  ASSERT_TRUE(master->status().exited) << master->describe();
  EXPECT_NE(master->status().code, 0) << master->describe();
  for (const std::string needle :
       {"population 10000 + archive_size 10000", "4.8 GB",
        "more than the 4.0 GB that the address-space limit (ulimit -v) allows"}) {
    EXPECT_NE(master->stderr_text().find(needle), std::string::npos)
        << "stderr does not name \"" << needle << "\": " << master->describe();
  }
  EXPECT_FALSE(fs::exists(out)) << "a refused run created " << out;
}

TEST_F(BadInput, MutationRateAboveOneIsRefused) {
  expect_refused(plus(zdt1_small(), {"--mutation-rate", "1.5"}),
                 {"mutation_rate", "1.5", "allowed"});
}

TEST_F(BadInput, UnknownProblemIsRefused) {
  expect_refused({"--problem", "nope", "--population", "20", "--generations", "10"},
                 {"problem", "nope", "zdt1"});
}

TEST_F(BadInput, MissingConfigFileIsRefused) {
  const std::string missing = (dir() / "missing-file.textproto").string();
  expect_refused({"--config", missing}, {"--config", missing});
}

TEST_F(BadInput, ConfigFileWithUnknownFieldIsRefused) {
  const fs::path config = dir() / "bad.textproto";
  write_file(config, "problem: ZDT1\npopulation: 20\nno_such_field: 3\n");
  expect_refused({"--config", config.string()}, {config.string(), "no_such_field", "line 3"});
}

TEST_F(BadInput, LocalWorkersZeroWithoutBindIsRefused) {
  const fs::path out = dir() / "out";
  auto master = run_master(
      "refused", plus(zdt1_small(), {"--out", out.string(), "--local-workers", "0"}), 20s);
  ASSERT_TRUE(master->status().exited) << master->describe();
  EXPECT_NE(master->status().code, 0) << master->describe();
  EXPECT_NE(master->stderr_text().find("--local-workers 0"), std::string::npos)
      << master->describe();
  EXPECT_NE(master->stderr_text().find("--bind"), std::string::npos) << master->describe();
  EXPECT_FALSE(fs::exists(out));
}

// An endpoint ZeroMQ cannot bind is an invalid --bind value: refused naming the flag and value,
// before anything is written.
TEST_F(BadInput, InvalidBindEndpointIsRefusedNamingTheFlag) {
  expect_refused(plus(zdt1_small(), {"--bind", "nonsense://x"}), {"--bind", "nonsense://x"});
}

TEST_F(BadInput, BindAddressInUseIsRefusedNamingTheEndpoint) {
  // Hold a listening socket on a port, then ask the master to bind it.
  const HeldPort held;
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(held.port());
  expect_refused(plus(zdt1_small(), {"--bind", endpoint}), {"--bind", endpoint, "in use"});
}

TEST_F(BadInput, WorkerWithInvalidConnectEndpointIsRefusedNamingTheFlag) {
  auto worker = start(worker_binary(), "worker", {"--connect", "nonsense"});
  worker->wait(20s);
  ASSERT_TRUE(worker->status().exited) << worker->describe();
  EXPECT_NE(worker->status().code, 0) << worker->describe();
  EXPECT_NE(worker->stderr_text().find("--connect"), std::string::npos) << worker->describe();
  EXPECT_NE(worker->stderr_text().find("nonsense"), std::string::npos) << worker->describe();
}

TEST_F(BadInput, WorkerWithZeroSlotsIsRefused) {
  auto worker =
      start(worker_binary(), "worker", {"--connect", "tcp://127.0.0.1:1", "--slots", "0"});
  worker->wait(20s);
  ASSERT_TRUE(worker->status().exited) << worker->describe();
  EXPECT_NE(worker->status().code, 0) << worker->describe();
  EXPECT_NE(worker->stderr_text().find("--slots"), std::string::npos) << worker->describe();
}

TEST_F(BadInput, FinishedRunIsNotOverwrittenWithoutResume) {
  RunSpec spec;
  spec.seed = 51;
  spec.generations = 10;
  const fs::path out = reference_run("run", spec);
  ASSERT_FALSE(HasFailure());
  const auto before = snapshot_tree(out);
  ASSERT_TRUE(before.count("archive.csv")) << out;

  auto again = run_master("again", spec.args(out), 20s);
  ASSERT_TRUE(again->status().exited) << again->describe();
  EXPECT_NE(again->status().code, 0) << again->describe();
  EXPECT_NE(again->stderr_text().find("--resume"), std::string::npos) << again->describe();
  EXPECT_NE(again->stderr_text().find(out.string()), std::string::npos) << again->describe();
  const auto after = snapshot_tree(out);
  EXPECT_TRUE(after.at("archive.csv") == before.at("archive.csv"))
      << "archive.csv was rewritten (bytes or mtime changed)";
  EXPECT_TRUE(after == before) << "files in the finished run changed";
}

TEST_F(BadInput, ResumeWithAnotherSeedIsRefusedNamingSeed) {
  RunSpec spec;
  spec.seed = 52;
  spec.generations = 10;
  const fs::path out = reference_run("run", spec);
  ASSERT_FALSE(HasFailure());
  RunSpec other = spec;
  other.seed = 53;
  expect_resume_refused(out, other, {"seed", "53"});
}

TEST_F(BadInput, ResumeWithFewerGenerationsThanDoneIsRefused) {
  RunSpec spec;
  spec.seed = 56;
  spec.generations = 10;
  const fs::path out = reference_run("run", spec);
  ASSERT_FALSE(HasFailure());
  RunSpec fewer = spec;
  fewer.generations = 5;
  expect_resume_refused(out, fewer, {"generations = 5"});
}

TEST_F(BadInput, CorruptNewestCheckpointFallsBackToThePreviousOne) {
  const RunSpec spec = slow_spec(54);
  RunSpec reference = spec;
  reference.delay_ms = 0;
  const fs::path expected = reference_run("reference", reference);
  const fs::path out = interrupted_run(spec);
  ASSERT_FALSE(HasFailure());
  const auto files = checkpoints_newest_first(out);
  ASSERT_GE(files.size(), 2u);
  flip_a_byte(files[0]);

  RunSpec resume = spec;
  resume.extra = {"--resume"};
  auto resumed = run_master("resumed", resume.args(out));
  ASSERT_TRUE(resumed->status().ok()) << resumed->describe();
  const std::string err = resumed->stderr_text();
  EXPECT_NE(err.find("warn"), std::string::npos) << err;
  EXPECT_NE(err.find("corrupt"), std::string::npos) << err;
  EXPECT_NE(err.find(files[0].filename().string()), std::string::npos)
      << "the warning does not name the corrupt file: " << err;
  EXPECT_NE(err.find("resuming from " + files[1].string()), std::string::npos) << err;
  expect_same_results(expected, out);
}

TEST_F(BadInput, AllCheckpointsCorruptRefusesToResumeAndOverwritesNothing) {
  const fs::path out = interrupted_run(slow_spec(55));
  ASSERT_FALSE(HasFailure());
  const auto files = checkpoints_newest_first(out);
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) flip_a_byte(f);
  expect_resume_refused(out, slow_spec(55), {"checkpoint", files[0].filename().string()});
}

}  // namespace
}  // namespace longjump::it
