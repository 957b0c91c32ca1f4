// env.sim_latency_ms in a real worker process: each rollout's stepping time (the learner's
// status, iteration_us.collect) grows by one wait per decision step, n_steps x 20 ms, and
// the waiting worker uses little CPU for it (its /proc times against the wall clock).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::LocalCluster;
using testing::TempDir;
using testing::WaitFor;

// utime + stime of process `pid`, in seconds (fields 14 and 15 of /proc/PID/stat).
double ProcessCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "(comm) "
  std::string field;
  long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  return static_cast<double>(utime + stime) / sysconf(_SC_CLK_TCK);
}

TEST(SimLatency, AWorkerWaitsOncePerDecisionStepAndSleepsThroughIt) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  auto sets = testing::EndlessSets();  // 2 envs, heartbeats every 100 ms
  // cartpole.yaml's 5 steps a rollout: 5 waits of 20 ms, one per step of both envs.
  sets.insert(sets.end(), {"env.sim_latency_ms=20", "eval.every_iters=0"});
  cluster.StartLearner(ConfigPath("cartpole.yaml"), sets);
  const size_t worker = cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 3; }, 30000))
      << cluster.LearnerLog();
  // The iteration time split fills after the first rate window (about a second).
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration_us().collect() > 0; }, 20000));
  const double cpu_before = ProcessCpuSeconds(cluster.worker(worker).pid());
  const auto begin = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const double cpu = ProcessCpuSeconds(cluster.worker(worker).pid()) - cpu_before;
  const wire::StatusReport report = cluster.Status();
  const double collect_us = report.iteration_us().collect();
  EXPECT_GE(collect_us, 5 * 20000.0) << "a rollout's 5 decision steps wait 20 ms each";
  EXPECT_LT(collect_us, 2 * 5 * 20000.0) << "one wait per decision step, not per env";
  // Bullet-free CartPole and 2 envs: the worker's CPU is its heartbeats and messages.
  EXPECT_LT(cpu, 0.3 * wall) << "worker cpu " << cpu << " s over " << wall << " s: it spins";
}

}  // namespace
}  // namespace dronerl
