// The evaluator's outcome when the machine, not the (config, genome), stops an evaluation: a long
// jump that runs out of memory is UNAVAILABLE (the master gives the task to another worker), not
// a FAILED that would enter the archive on one machine and slot count and not on another.
#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>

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

}  // namespace
}  // namespace longjump
