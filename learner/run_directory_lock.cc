// RunDirectoryLock: flock(LOCK_EX | LOCK_NB) on RUN_DIR/lock; the pid is written only once the
// lock is ours, so a refused learner leaves the file as the holder wrote it.
#include "learner/run_directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace dronerl {
namespace {

// The pid written in the lock file, or 0.
int ReadPid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return 0;
  return std::atoi(buf);
}

}  // namespace

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

Status RunDirectoryLock::Acquire(const std::filesystem::path& dir) {
  const std::string path = (dir / "lock").string();
  // O_CLOEXEC: workers a launcher starts must not inherit (and so keep) the lock.
  // O_NOFOLLOW: a planted link would have the pid written (and truncated) elsewhere.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0 && errno == ELOOP)
    return Status::IoError("refusing to open " + path +
                           ": it is a symbolic link (not followed; remove it)");
  if (fd < 0) return Status::IoError("cannot open " + path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const int holder = ReadPid(fd);
    ::close(fd);
    if (error == EWOULDBLOCK)
      return Status::IoError("run directory " + dir.string() + " is in use by pid " +
                             std::to_string(holder) + " (it holds " + path +
                             "); stop it, or choose another --run-dir");
    return Status::IoError("cannot lock " + path + ": " + std::strerror(error));
  }
  const int previous = ReadPid(fd);
  if (previous != 0 && previous != getpid()) taken_over_from_ = previous;
  const std::string pid = std::to_string(getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    const int error = errno;
    ::close(fd);
    return Status::IoError("cannot write " + path + ": " + std::strerror(error));
  }
  fd_ = fd;
  return Status::Ok();
}

}  // namespace dronerl
