// What a training run reports: the window of recent episodes behind mean_return and
// success_rate, and metrics.csv (one row per progress interval). Serial and distributed
// training share both.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <string>

#include "common/base/status.h"
#include "common/rl/a2c_learner.h"
#include "common/sim/env.h"

namespace dronerl {

// The last `capacity` finished episodes. Not thread-safe.
class EpisodeWindow {
 public:
  explicit EpisodeWindow(int capacity) : capacity_(capacity) {}
  void Add(double episode_return, Outcome outcome);
  int size() const { return static_cast<int>(returns_.size()); }
  bool full() const { return size() >= capacity_; }
  double mean_return() const;   // 0 when empty
  double success_rate() const;  // fraction of kSuccess; 0 when empty
  const std::deque<double>& returns() const { return returns_; }
  const std::deque<Outcome>& outcomes() const { return outcomes_; }

 private:
  int capacity_;
  std::deque<double> returns_;
  std::deque<Outcome> outcomes_;
};

struct MetricsRow {
  int64_t env_steps = 0;
  double wall_s = 0.0;
  double steps_per_sec = 0.0;
  double mean_return = 0.0;
  double success_rate = 0.0;
  A2CStats stats;                   // the latest update's
  double eval_success_rate = -1.0;  // periodic evaluation finished since the last row; < 0: none
};

// metrics.csv: a header on creation, appended to on resume. Each row is one write(2) to the
// file, so a crash loses at most the row being written; a row the disk refuses (full, gone
// read-only) is cut back off, so the file never holds half a row.
class MetricsCsv {
 public:
  static constexpr const char* kHeader =
      "env_steps,wall_s,steps_per_sec,mean_return,success_rate,policy_loss,value_loss,entropy,"
      "grad_norm,learning_rate,eval_success_rate";
  // Throws std::runtime_error when the file cannot be opened.
  explicit MetricsCsv(const std::filesystem::path& path);
  ~MetricsCsv();
  MetricsCsv(const MetricsCsv&) = delete;
  MetricsCsv& operator=(const MetricsCsv&) = delete;
  // IoError naming the file when the row could not be written (that row is lost).
  [[nodiscard]] Status Append(const MetricsRow& row);

 private:
  [[nodiscard]] Status WriteLine(const std::string& text);
  std::filesystem::path path_;
  int fd_ = -1;
};

// "1h02m", "3m20s", "12s".
std::string FormatDuration(double seconds);

}  // namespace dronerl
