// The learner's one clock: time since the process started serving, as its loop, its control
// dispatcher and its status read it (barrier time-outs, heartbeats and silence in ms, the
// iteration time split in us, uptime in s). Monotonic (steady_clock).
#pragma once

#include <chrono>
#include <cstdint>

namespace dronerl {

class LearnerClock {
 public:
  LearnerClock() : start_(std::chrono::steady_clock::now()) {}

  int64_t NowUs() const {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() -
                                                                 start_)
        .count();
  }
  int64_t NowMs() const { return NowUs() / 1000; }
  double WallS() const { return static_cast<double>(NowMs()) / 1000.0; }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace dronerl
