// One learner per run directory: an exclusive flock on RUN_DIR/lock, held for the life of
// the process (the kernel drops it when the holder dies, so a stale lock file is simply taken
// over). The file holds the holder's pid, so a refused second learner can name it.
#pragma once

#include <filesystem>
#include <string>

#include "common/base/status.h"

namespace dronerl {

class RunDirectoryLock {
 public:
  RunDirectoryLock() = default;
  ~RunDirectoryLock();  // releases the lock
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

  // Takes the lock of `dir` (which must exist) without waiting. IoError naming the
  // holder's pid when another process holds it; nothing in the directory changes then.
  [[nodiscard]] Status Acquire(const std::filesystem::path& dir);

  // The pid the lock file named before this process took it over (a dead holder), or 0.
  int taken_over_from() const { return taken_over_from_; }

 private:
  int fd_ = -1;
  int taken_over_from_ = 0;
};

}  // namespace dronerl
