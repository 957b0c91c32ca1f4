// A training run's directory: config.yaml (resolved), metrics.csv, train.log, checkpoints/,
// and a lock file that keeps it to one learner (learner/run_directory_lock.h). Creating one
// also tees the process's log into train.log until it is destroyed.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "common/app/config.h"
#include "learner/run_directory_lock.h"

namespace spdlog {
class logger;
}

namespace dronerl {

class RunDirectory {
 public:
  // `path` empty -> runs/<UTC timestamp>. Creates the directories; writes config.yaml (unless
  // resuming, which keeps the original beside a config.resume.yaml of this invocation).
  // Throws std::runtime_error, having written nothing, when another process holds the
  // directory's lock, or when a fresh run (no `resume`) finds another run's checkpoints there;
  // and on I/O failure.
  RunDirectory(const std::string& path, const Config& config, bool resume);
  ~RunDirectory();  // restores the previous default logger
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path metrics_csv() const { return path_ / "metrics.csv"; }
  std::filesystem::path checkpoints() const { return path_ / "checkpoints"; }

 private:
  std::filesystem::path path_;
  RunDirectoryLock lock_;
  std::shared_ptr<spdlog::logger> previous_logger_;
};

}  // namespace dronerl
