#include "common/open_file_limit.hpp"

#include <sys/resource.h>

#include <algorithm>

namespace longjump {

std::uint64_t raise_open_file_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return 0;
  constexpr rlim_t kNrOpen = rlim_t{1} << 20;  // Linux's default /proc/sys/fs/nr_open
  const rlim_t wanted = limit.rlim_max == RLIM_INFINITY ? kNrOpen : limit.rlim_max;
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur < wanted) {
    rlimit raised = limit;
    raised.rlim_cur = wanted;
    // Above nr_open the kernel refuses (EPERM); try what it surely allows, the hard limit's
    // own value capped, and keep the old one otherwise.
    if (setrlimit(RLIMIT_NOFILE, &raised) != 0 && wanted > kNrOpen) {
      raised.rlim_cur = std::max(limit.rlim_cur, kNrOpen);
      setrlimit(RLIMIT_NOFILE, &raised);
    }
  }
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return 0;
  return limit.rlim_cur;
}

}  // namespace longjump
