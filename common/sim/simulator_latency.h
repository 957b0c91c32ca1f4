// An emulated simulator cost: env.sim_latency_ms, drawn per decision step -> Wait() sleeps
// that long. It stands for one call to an external batched simulator (AirSim, Gazebo, a
// rendered depth camera) that takes milliseconds per step of all of a process's envs, so one
// wait covers the whole batch of E envs. The wait sleeps (no spinning): a process that waits
// on its simulator uses almost no CPU, which is what lets a 2-core machine emulate many of
// them. It touches no env and no RNG of the rollout, so the experience, and the weights it
// trains, are those of a run without it. The training collector alone waits (RolloutCollector);
// evaluation flights do not.
//
// Thread safety: one SimulatorLatency belongs to one collector's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "common/sim/env_options.h"
#include "common/sim/gaussian_stream.h"

namespace dronerl {

class SimulatorLatency {
 public:
  // Each wait is median_ms * exp(jitter * z), z standard normal: a lognormal whose median is
  // median_ms and whose sigma is `jitter` (0: every wait is median_ms, no draw is made). The
  // stream of z is seeded by `seed` alone, so a run with a fixed seed waits the same sequence.
  // REQUIRES: median_ms >= 0, jitter >= 0, both finite (EnvOptions' Visit checks them).
  SimulatorLatency(double median_ms, double jitter, uint64_t seed);

  // The next wait, drawn from the stream (each call takes one draw when jitter > 0).
  std::chrono::nanoseconds NextWait();

  // Sleeps for NextWait(), to a steady-clock deadline (a wake-up that comes early sleeps
  // again, so a wait is never shorter than drawn).
  void Wait();

 private:
  double median_ms_;
  double jitter_;
  GaussianStream normal_;
};

// The latency of a collector with this env section, or nothing when env.sim_latency_ms is 0
// (today's behaviour: no wait, no draw). The seed mixes the run's train.seed with the global
// index of the collector's first env (0 in serial mode, the welcome's env offset in a worker),
// so each worker of a run waits its own reproducible sequence, and a worker that holds all
// the envs waits the sequence serial mode does.
std::optional<SimulatorLatency> MakeSimulatorLatency(const EnvOptions& env, uint64_t train_seed,
                                                     int64_t first_env_index);

}  // namespace dronerl
