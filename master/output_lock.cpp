#include "master/output_lock.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "master/run_driver.hpp"

namespace longjump {
namespace {

// A write lock on the whole file.
struct flock whole_file() {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = 0;
  lock.l_len = 0;
  return lock;
}

// The pid of the process holding the lock, as the kernel tells it, or empty.
std::string holder_of(int fd) {
  struct flock probe = whole_file();
  if (::fcntl(fd, F_GETLK, &probe) != 0 || probe.l_type == F_UNLCK || probe.l_pid <= 0) return {};
  return std::to_string(probe.l_pid);
}

}  // namespace

OutputLock::OutputLock(const std::filesystem::path& dir, const char* advice) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError("cannot create " + dir.string() + ": " + ec.message());
  const std::filesystem::path file = dir / kFileName;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RunError("cannot open " + file.string() + ": " + std::strerror(errno));
  struct flock lock = whole_file();
  if (::fcntl(fd_, F_SETLK, &lock) != 0) {
    const int error = errno;
    const bool held = error == EACCES || error == EAGAIN;
    const std::string pid = held ? holder_of(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (held) {
      throw RunError(dir.string() + " is in use by another longjump-master" +
                     (pid.empty() ? std::string() : " (pid " + pid + ")") + ", which holds " +
                     file.string() + "; " + advice);
    }
    throw RunError("cannot lock " + file.string() + ": " + std::strerror(error));
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace longjump
