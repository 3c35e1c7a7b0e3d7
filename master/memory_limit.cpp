#include "master/memory_limit.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace longjump {
namespace {

// A limit file's number; nothing for "max" (cgroup v2's none) or text that is not a number.
// cgroup v1 writes its none as a number near 2^63, which then never binds.
std::optional<std::uint64_t> parse_bytes(const std::string& text) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  while (end > begin && (end[-1] == '\n' || end[-1] == ' ')) --end;
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || ptr == begin) return std::nullopt;
  return value;
}

// "/a/b/c" -> "/a/b/c", "/a/b", "/a", "" (the root): a parent's limit binds its children too.
std::vector<std::string> path_and_ancestors(std::string path) {
  std::vector<std::string> out;
  while (!path.empty() && path.back() == '/') path.pop_back();
  while (true) {
    out.push_back(path);
    const auto slash = path.rfind('/');
    if (slash == std::string::npos || path.empty()) break;
    path.erase(slash);
  }
  return out;
}

void consider(MemoryLimit& least, std::optional<std::uint64_t> bytes, const std::string& source) {
  if (bytes && *bytes > 0 && *bytes < least.bytes) least = {*bytes, source};
}

}  // namespace

MemoryLimit least_memory_limit(const MemorySources& s) {
  MemoryLimit least{std::numeric_limits<std::uint64_t>::max(), "nothing (no limit found)"};
  if (s.physical_bytes > 0) least = {s.physical_bytes, "this machine's memory"};
  // /proc/self/cgroup: "hierarchy:controllers:path" a line; v2 is "0::path", v1's memory
  // controller a line whose controllers include "memory". Without a cgroup namespace the path is
  // the host's, which a container may not have mounted: then only its root's file is there.
  std::istringstream lines(s.proc_self_cgroup);
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find(':');
    const auto second = first == std::string::npos ? first : line.find(':', first + 1);
    if (second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string path = line.substr(second + 1);
    std::string directory, file;
    if (line.compare(0, first, "0") == 0 && controllers.empty()) {
      directory = s.cgroup_root;
      file = "memory.max";
    } else if (("," + controllers + ",").find(",memory,") != std::string::npos) {
      directory = s.cgroup_root + "/memory";
      file = "memory.limit_in_bytes";
    } else {
      continue;
    }
    for (const std::string& at : path_and_ancestors(path)) {
      const std::string limit_file = directory + at + "/" + file;
      if (const auto text = s.read_file(limit_file)) {
        consider(least, parse_bytes(*text), "the cgroup limit " + limit_file);
      }
    }
  }
  consider(least, s.address_space_limit_bytes, "the address-space limit (ulimit -v)");
  consider(least, s.data_limit_bytes, "the data-segment limit (ulimit -d)");
  return least;
}

MemoryLimit memory_limit() {
  MemorySources s;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0)
    s.physical_bytes = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  s.read_file = [](const std::string& path) -> std::optional<std::string> {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  };
  s.proc_self_cgroup = s.read_file("/proc/self/cgroup").value_or("");
  const auto soft = [](int resource) -> std::uint64_t {
    rlimit limit{};
    if (::getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 0;
    return static_cast<std::uint64_t>(limit.rlim_cur);
  };
  s.address_space_limit_bytes = soft(RLIMIT_AS);
  s.data_limit_bytes = soft(RLIMIT_DATA);
  return least_memory_limit(s);
}

}  // namespace longjump
