// RunDirectory: layout of a run's outputs and the log tee.
#include "learner/run_directory.h"

#include <fcntl.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "common/base/build_info.h"
#include "common/rl/checkpoint.h"

namespace dronerl {
namespace fs = std::filesystem;

namespace {
std::string TimestampName() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return std::string("runs/") + buf;
}
// train.log's sink. spdlog's file sink opens by name and would follow a link planted in the
// run directory, so the file is opened here with O_NOFOLLOW and the sink writes to that fd.
class LogFileSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit LogFileSink(const fs::path& path)
      : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644)) {
    if (fd_ < 0 && errno == ELOOP)
      throw std::runtime_error("refusing to open " + path.string() +
                               ": it is a symbolic link (not followed; remove it)");
    if (fd_ < 0)
      throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  }
  ~LogFileSink() override { ::close(fd_); }
  LogFileSink(const LogFileSink&) = delete;
  LogFileSink& operator=(const LogFileSink&) = delete;

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t line;
    formatter_->format(msg, line);
    // A log line that does not fit (full disk) is lost; training goes on.
    (void)!::write(fd_, line.data(), line.size());
  }
  void flush_() override {}  // every line is written through at once

 private:
  int fd_;
};

}  // namespace

RunDirectory::RunDirectory(const std::string& path, const Config& config, bool resume)
    : path_(path.empty() ? TimestampName() : path) {
  std::error_code ec;
  fs::create_directories(path_ / "checkpoints", ec);
  if (ec)
    throw std::runtime_error("cannot create run directory " + path_.string() + ": " + ec.message());
  if (const Status s = lock_.Acquire(path_); !s.ok()) throw std::runtime_error(s.message());
  if (!resume) {
    // A fresh run beside another run's checkpoints would mix two series (and --resume would
    // later pick the wrong one): refuse before anything is written.
    const auto existing = CheckpointStore(checkpoints(), 1).List();
    if (!existing.empty())
      throw std::runtime_error("run directory " + path_.string() + " holds another run's " +
                               "checkpoints (" + existing.front().filename().string() +
                               ", ...): pass --resume to continue that run, or choose another " +
                               "--run-dir");
  }
  const fs::path config_file = path_ / (resume ? "config.resume.yaml" : "config.yaml");
  // The first line names the build that ran (a YAML comment: the file parses as before).
  WriteFileAtomically(config_file, "# " + std::string(BuildLine()) + "\n" + ConfigToYaml(config));

  previous_logger_ = spdlog::default_logger();
  auto file_sink = std::make_shared<LogFileSink>(path_ / "train.log");
  std::vector<spdlog::sink_ptr> sinks(previous_logger_->sinks().begin(),
                                      previous_logger_->sinks().end());
  sinks.push_back(file_sink);
  auto logger = std::make_shared<spdlog::logger>("dronerl", sinks.begin(), sinks.end());
  logger->set_level(previous_logger_->level());
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
  if (lock_.taken_over_from() != 0)
    spdlog::info("run directory {}: took over the lock of pid {}, which is gone", path_.string(),
                 lock_.taken_over_from());
}

RunDirectory::~RunDirectory() {
  spdlog::default_logger()->flush();
  spdlog::set_default_logger(previous_logger_);
}

}  // namespace dronerl
