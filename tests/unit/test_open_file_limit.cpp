// common/open_file_limit.hpp: the soft limit of open files goes up to the hard one, never down.
// The test sets this process's own limits (each test runs as a process of its own under ctest).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "common/open_file_limit.hpp"

namespace longjump {
namespace {

rlimit current() {
  rlimit limit{};
  EXPECT_EQ(getrlimit(RLIMIT_NOFILE, &limit), 0);
  return limit;
}

TEST(OpenFileLimit, TheSoftLimitIsRaisedToTheHardOne) {
  rlimit limit = current();
  if (limit.rlim_max != RLIM_INFINITY && limit.rlim_max <= 64) GTEST_SKIP() << "hard limit 64";
  limit.rlim_cur = 64;
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &limit), 0);
  const std::uint64_t raised = raise_open_file_limit();
  const rlimit after = current();
  EXPECT_EQ(raised, after.rlim_cur);
  EXPECT_GT(after.rlim_cur, 64u);
  if (limit.rlim_max != RLIM_INFINITY) {
    EXPECT_LE(after.rlim_max, limit.rlim_max);
    EXPECT_TRUE(after.rlim_cur == limit.rlim_max || after.rlim_cur == (rlim_t{1} << 20));
  }
}

TEST(OpenFileLimit, ALimitAlreadyAtTheHardOneStays) {
  const rlimit before = current();
  raise_open_file_limit();
  const rlimit once = current();
  EXPECT_GE(once.rlim_cur, before.rlim_cur);
  EXPECT_EQ(raise_open_file_limit(), once.rlim_cur);
  EXPECT_EQ(current().rlim_max, before.rlim_max);
}

}  // namespace
}  // namespace longjump
