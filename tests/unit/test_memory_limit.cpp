// The memory a process may use, from synthetic sources (master/memory_limit.hpp): the least of
// the machine's memory, every cgroup limit on its path up to the root (v2 memory.max, v1
// memory.limit_in_bytes; a parent's binds its children, as the kernel's cgroup documentation
// says), and the rlimits, each named. The real wiring is BadInput's test under ulimit -v.
#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <string>

#include "master/memory_limit.hpp"

namespace longjump {
namespace {

constexpr std::uint64_t kGB = 1'000'000'000;

MemorySources with_files(std::string proc_self_cgroup, std::map<std::string, std::string> files) {
  MemorySources s;
  s.physical_bytes = 24 * kGB;
  s.proc_self_cgroup = std::move(proc_self_cgroup);
  s.read_file = [files = std::move(files)](const std::string& path) -> std::optional<std::string> {
    const auto it = files.find(path);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  return s;
}

TEST(MemoryLimit, WithoutLimitsItIsTheMachinesMemory) {
  const MemoryLimit m = least_memory_limit(with_files("0::/\n", {}));
  EXPECT_EQ(m.bytes, 24 * kGB);
  EXPECT_EQ(m.source, "this machine's memory");
}

TEST(MemoryLimit, ACgroupV2ParentsLimitBindsItsChild) {
  const MemoryLimit m = least_memory_limit(
      with_files("0::/job/step\n", {{"/sys/fs/cgroup/job/step/memory.max", "max\n"},
                                    {"/sys/fs/cgroup/job/memory.max", "4000000000\n"}}));
  EXPECT_EQ(m.bytes, 4 * kGB);
  EXPECT_EQ(m.source, "the cgroup limit /sys/fs/cgroup/job/memory.max");
}

TEST(MemoryLimit, AContainersCgroupV2RootFileIsRead) {
  // Without a cgroup namespace the path is the host's, absent in the container: its root's file.
  const MemoryLimit m = least_memory_limit(with_files(
      "0::/system.slice/docker-1.scope\n", {{"/sys/fs/cgroup/memory.max", "2000000000"}}));
  EXPECT_EQ(m.bytes, 2 * kGB);
}

TEST(MemoryLimit, ACgroupV1MemoryControllersLimitIsRead) {
  const MemoryLimit m = least_memory_limit(
      with_files("5:cpu,cpuacct:/\n4:memory:/process_api/abc\n0::/\n",
                 {{"/sys/fs/cgroup/memory/process_api/abc/memory.limit_in_bytes", "3000000000\n"},
                  {"/sys/fs/cgroup/memory/memory.limit_in_bytes", "9223372036854771712\n"}}));
  EXPECT_EQ(m.bytes, 3 * kGB);
  EXPECT_EQ(m.source,
            "the cgroup limit /sys/fs/cgroup/memory/process_api/abc/memory.limit_in_bytes");
}

TEST(MemoryLimit, TheAddressSpaceAndDataLimitsAreNamed) {
  MemorySources s = with_files("0::/\n", {});
  s.address_space_limit_bytes = 8 * kGB;
  EXPECT_EQ(least_memory_limit(s).source, "the address-space limit (ulimit -v)");
  s.data_limit_bytes = 6 * kGB;
  const MemoryLimit m = least_memory_limit(s);
  EXPECT_EQ(m.bytes, 6 * kGB);
  EXPECT_EQ(m.source, "the data-segment limit (ulimit -d)");
}

TEST(MemoryLimit, FilesThatDoNotParseSetNoLimit) {
  const MemoryLimit m =
      least_memory_limit(with_files("garbage\n0::/a\n", {{"/sys/fs/cgroup/a/memory.max", "12abc"},
                                                         {"/sys/fs/cgroup/memory.max", ""}}));
  EXPECT_EQ(m.bytes, 24 * kGB);
}

}  // namespace
}  // namespace longjump
