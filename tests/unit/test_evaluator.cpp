// The evaluator's outcome when the machine, not the (config, genome), stops an evaluation: a long
// jump that runs out of memory is UNAVAILABLE (the master gives the task to another worker), not
// a FAILED that would enter the archive on one machine and slot count and not on another.
#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "common/config.hpp"
#include "common/problem_info.hpp"
#include "worker/evaluator.hpp"

namespace longjump {
namespace {

// VmSize of this process, in bytes (0 if /proc cannot tell).
std::size_t address_space_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.starts_with("VmSize:")) return std::stoull(line.substr(7)) * 1024;
  }
  return 0;
}

TEST(Evaluator, ALongJumpThatRunsOutOfMemoryIsUnavailableNotAFailure) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no limit can be set "
                  "just above what this process maps";
#endif
  // Every allocation of 1 KiB or more is its own mapping, given back when freed (glibc would
  // otherwise raise the threshold and serve the starved landing from the heap the first one left).
  ASSERT_EQ(mallopt(M_MMAP_THRESHOLD, 1024), 1);
  RunConfig layered = load_preset("quick");
  // A small bed, settled in a second or two; a landing of a few hundred milliseconds.
  overlay(layered, parse_textproto("sand { window_length_m: 1.5 pit_depth_m: 0.12 } "
                                   "simulation { duration_s: 1.0 control_duration_s: 1.0 }",
                                   "test"));
  const RunConfig effective = make_effective(layered);
  const auto evaluator = make_evaluator(effective);  // settles the bed
  const std::string genome(problem_info(effective).layout.packed_bytes(), '\0');

  const EvaluationOutcome unlimited = evaluator->evaluate(genome);
  ASSERT_TRUE(unlimited.ok) << unlimited.error;

  // The address space limited to what the process maps now: each landing
  // allocates its own world (its disks, contacts and traces), which must now fail.
  malloc_trim(0);
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &before), 0);
  const std::size_t mapped = address_space_bytes();
  ASSERT_GT(mapped, 0u);
  rlimit limited = before;
  limited.rlim_cur = mapped;
  ASSERT_EQ(setrlimit(RLIMIT_AS, &limited), 0);
  const EvaluationOutcome starved = evaluator->evaluate(genome);
  ASSERT_EQ(setrlimit(RLIMIT_AS, &before), 0);

  EXPECT_TRUE(starved.unavailable) << "ok " << starved.ok << ": " << starved.error;
  EXPECT_FALSE(starved.ok);
  EXPECT_NE(starved.error.find("ran out of memory"), std::string::npos) << starved.error;
  EXPECT_EQ(to_result(starved, 7, 0, 0.0).status(), v1::UNAVAILABLE);
  EXPECT_EQ(to_result(unlimited, 7, 0, 0.0).status(), v1::OK);

  // With the memory back the same evaluation gives the same answer as before.
  const EvaluationOutcome again = evaluator->evaluate(genome);
  ASSERT_TRUE(again.ok) << again.error;
  EXPECT_EQ(again.objectives, unlimited.objectives);
}

// max_evaluation_wall_time_s is read at every body step of a landing, whose step holds as many
// sand steps as the config asks (here 500, some 10 ms a step): an evaluation is cut off within a
// step or so of its limit (0.507-0.512 s for 0.5 s here). Before, the landing read it every 64
// body steps like the flight, and ran on past it (0.94-0.98 s here).
TEST(Evaluator, ALandingIsCutOffWithinABodyStepOfItsWallTimeLimit) {
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
  GTEST_SKIP() << "a body step of this build (unoptimised, or under AddressSanitizer) can take "
                  "longer than the margin the limit is held to; the release build checks it";
#endif
  RunConfig layered = load_preset("quick");
  overlay(layered, parse_textproto("sand { window_length_m: 2.0 pit_depth_m: 0.3 "
                                   "steps_per_contact: 1000 } "
                                   "simulation { duration_s: 1.0 control_duration_s: 1.0 } "
                                   "max_evaluation_wall_time_s: 0.5",
                                   "test"));
  const RunConfig effective = make_effective(layered);
  const auto evaluator = make_evaluator(effective);
  const std::string genome(problem_info(effective).layout.packed_bytes(), '\0');
  const auto start = std::chrono::steady_clock::now();
  const EvaluationOutcome cut = evaluator->evaluate(genome);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(cut.ok);
  EXPECT_NE(cut.error.find("max_evaluation_wall_time_s"), std::string::npos) << cut.error;
  // In the landing: the sand is laid as the body nears it, from about 0.69 s.
  const std::string at = "cut off at simulated t = ";
  const std::size_t t = cut.error.find(at);
  ASSERT_NE(t, std::string::npos) << cut.error;
  EXPECT_GT(std::stod(cut.error.substr(t + at.size())), 0.65)
      << "not in the landing: " << cut.error;
  EXPECT_LT(wall_s, 0.5 + 0.15) << cut.error;
  std::printf("cut off after %.3f s of wall time (limit 0.5 s): %s\n", wall_s, cut.error.c_str());
}

}  // namespace
}  // namespace longjump
