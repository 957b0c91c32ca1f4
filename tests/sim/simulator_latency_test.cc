// The emulated simulator's wait: its draws (median, sigma, per-seed streams) and its sleep,
// which takes wall time but almost no CPU time.
#include "common/sim/simulator_latency.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dronerl {
namespace {

double ThreadCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::vector<double> DrawsMs(SimulatorLatency& latency, int n) {
  std::vector<double> ms;
  for (int i = 0; i < n; ++i)
    ms.push_back(std::chrono::duration<double, std::milli>(latency.NextWait()).count());
  return ms;
}

TEST(SimulatorLatencyTest, WithoutJitterEveryWaitIsTheMedian) {
  SimulatorLatency latency(20.0, 0.0, 7);
  for (double ms : DrawsMs(latency, 100)) EXPECT_NEAR(ms, 20.0, 1e-6);
}

TEST(SimulatorLatencyTest, JitterDrawsALognormalOfThatMedianAndSigma) {
  SimulatorLatency latency(20.0, 1.0, 11);
  std::vector<double> ms = DrawsMs(latency, 40001);
  std::vector<double> logs;
  for (double m : ms) logs.push_back(std::log(m));
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  EXPECT_NEAR(ms[ms.size() / 2], 20.0, 0.5);  // the median's standard error here is ~0.16 ms
  double mean = 0, var = 0;
  for (double l : logs) mean += l / logs.size();
  for (double l : logs) var += (l - mean) * (l - mean) / (logs.size() - 1);
  EXPECT_NEAR(mean, std::log(20.0), 0.02);
  EXPECT_NEAR(std::sqrt(var), 1.0, 0.02);  // sigma = the jitter
}

TEST(SimulatorLatencyTest, EachWorkerHasItsOwnReproducibleStream) {
  EnvOptions env;
  EXPECT_FALSE(MakeSimulatorLatency(env, 1, 0).has_value());  // 0 ms: no wait at all
  env.sim_latency_ms = 20;
  env.sim_latency_jitter = 0.5;
  auto a = MakeSimulatorLatency(env, 1, 16);
  auto again = MakeSimulatorLatency(env, 1, 16);
  auto other_worker = MakeSimulatorLatency(env, 1, 32);
  auto other_run = MakeSimulatorLatency(env, 2, 16);
  ASSERT_TRUE(a && again && other_worker && other_run);
  const std::vector<double> draws = DrawsMs(*a, 50);
  EXPECT_EQ(draws, DrawsMs(*again, 50));
  EXPECT_NE(draws, DrawsMs(*other_worker, 50));
  EXPECT_NE(draws, DrawsMs(*other_run, 50));
}

TEST(SimulatorLatencyTest, WaitSleepsTheWholeWaitWithoutSpinning) {
  SimulatorLatency latency(20.0, 0.0, 3);
  const double cpu_before = ThreadCpuSeconds();
  const auto begin = std::chrono::steady_clock::now();
  for (int i = 0; i < 10; ++i) latency.Wait();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const double cpu = ThreadCpuSeconds() - cpu_before;
  EXPECT_GE(wall, 10 * 0.020);
  EXPECT_LT(cpu, 0.2 * wall) << "wall " << wall << " s, cpu " << cpu << " s";
}

}  // namespace
}  // namespace dronerl
