// SimulatorLatency: a lognormal draw per decision step and a sleep to a steady deadline.
#include "common/sim/simulator_latency.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "common/base/split_mix64.h"

namespace dronerl {

SimulatorLatency::SimulatorLatency(double median_ms, double jitter, uint64_t seed)
    : median_ms_(median_ms), jitter_(jitter) {
  normal_.Seed(seed);
}

std::chrono::nanoseconds SimulatorLatency::NextWait() {
  const double ms = jitter_ > 0 ? median_ms_ * std::exp(jitter_ * normal_.Next()) : median_ms_;
  // A far tail of the lognormal must not overflow the count; a day is beyond any run's wait.
  const double ns = std::min(ms * 1e6, 86400e9);
  return std::chrono::nanoseconds(static_cast<int64_t>(ns));
}

void SimulatorLatency::Wait() {
  const auto deadline = std::chrono::steady_clock::now() + NextWait();
  while (std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_until(deadline);
}

std::optional<SimulatorLatency> MakeSimulatorLatency(const EnvOptions& env, uint64_t train_seed,
                                                     int64_t first_env_index) {
  if (env.sim_latency_ms == 0) return std::nullopt;
  // Apart from the collector's and the network's streams: a constant of this stream's own.
  // Hashed, so nearby inputs (train seeds, env offsets) give unrelated stream seeds and two
  // workers' streams do not overlap (GaussianStream's own steps are additive).
  const uint64_t seed = SplitMix64::Hash(SplitMix64::Hash(train_seed ^ 0x5AD1A7E9C0FFEE11ull) ^
                                         static_cast<uint64_t>(first_env_index));
  return SimulatorLatency(env.sim_latency_ms, env.sim_latency_jitter, seed);
}

}  // namespace dronerl
