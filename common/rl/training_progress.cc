// EpisodeWindow and MetricsCsv.
#include "common/rl/training_progress.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dronerl {

void EpisodeWindow::Add(double episode_return, Outcome outcome) {
  returns_.push_back(episode_return);
  outcomes_.push_back(outcome);
  while (size() > capacity_) {
    returns_.pop_front();
    outcomes_.pop_front();
  }
}

double EpisodeWindow::mean_return() const {
  if (returns_.empty()) return 0.0;
  double sum = 0.0;
  for (double r : returns_) sum += r;
  return sum / static_cast<double>(returns_.size());
}

double EpisodeWindow::success_rate() const {
  if (outcomes_.empty()) return 0.0;
  int reached = 0;
  for (Outcome o : outcomes_) reached += o == Outcome::kSuccess;
  return static_cast<double>(reached) / static_cast<double>(outcomes_.size());
}

MetricsCsv::MetricsCsv(const std::filesystem::path& path) : path_(path) {
  // O_NOFOLLOW: a link planted in the run directory would have rows appended elsewhere.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw std::runtime_error("refusing to open " + path.string() +
                             ": it is a symbolic link (not followed; remove it)");
  if (fd_ < 0)
    throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && st.st_size == 0) {
    if (const Status s = WriteLine(std::string(kHeader) + "\n"); !s.ok())
      throw std::runtime_error(s.message());
  }
}

MetricsCsv::~MetricsCsv() {
  if (fd_ >= 0) ::close(fd_);
}

Status MetricsCsv::WriteLine(const std::string& text) {
  struct stat st {};
  const off_t before = ::fstat(fd_, &st) == 0 ? st.st_size : -1;
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      if (written > 0 && before >= 0) (void)::ftruncate(fd_, before);  // no half rows
      return Status::IoError("cannot write " + path_.string() + ": " + std::strerror(error));
    }
    written += static_cast<size_t>(n);
  }
  return Status::Ok();
}

namespace {

// One number as one CSV field, whatever its value: `decimals` fixed decimals for ordinary
// magnitudes, %.6g beyond 1e15 (a return of 1e300 in %.4f is 306 characters, and once cut
// by a row buffer it took the row's end with it), "nan" / "inf" / "-inf" as printf writes them.
std::string CsvNumber(double v, int decimals) {
  char text[64];
  if (std::isfinite(v) && std::fabs(v) < 1e15)
    std::snprintf(text, sizeof text, "%.*f", decimals, v);
  else
    std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string CsvGeneral(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

Status MetricsCsv::Append(const MetricsRow& r) {
  std::string text = std::to_string(r.env_steps) + "," + CsvNumber(r.wall_s, 3) + "," +
                     CsvNumber(r.steps_per_sec, 1) + "," + CsvNumber(r.mean_return, 4) + "," +
                     CsvNumber(r.success_rate, 4) + "," + CsvGeneral(r.stats.policy_loss) + "," +
                     CsvGeneral(r.stats.value_loss) + "," + CsvGeneral(r.stats.entropy) + "," +
                     CsvGeneral(r.stats.grad_norm) + "," + CsvGeneral(r.stats.learning_rate) + ",";
  if (r.eval_success_rate >= 0) text += CsvNumber(r.eval_success_rate, 4);
  return WriteLine(text + "\n");
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", s);
  }
  return buf;
}

}  // namespace dronerl
