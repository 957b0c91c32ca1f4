// Equivalence: with a fixed seed, the same total envs and no failures, a learner with two
// workers (2 envs each, over TCP loopback) ends with exactly serial mode's weights (4 envs in
// one process) after K iterations. Exact, not approximate: each env's RNG is seeded from its
// global index, the learner merges the barrier's rollouts into serial mode's batch layout and
// calls the same A2C update, and the weights travel as raw floats and doubles.
#include <gtest/gtest.h>

#include "common/rl/checkpoint.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::BinPath;
using testing::ConfigPath;
using testing::LocalCluster;
using testing::TempDir;

proto::Checkpoint NewestCheckpoint(const std::string& run_dir) {
  CheckpointStore store(run_dir + "/checkpoints", 3);
  proto::Checkpoint checkpoint;
  const auto path = store.LoadNewest(nullptr, &checkpoint);
  EXPECT_TRUE(path.has_value()) << "no checkpoint in " << run_dir;
  return checkpoint;
}

TEST(DistEquivalence, TwoWorkersEndWithSerialModesWeights) {
  TempDir dir;
  constexpr int kIterations = 30;  // 30 x 5 steps x 4 envs
  const std::vector<std::string> common = {
      "train.total_env_steps=" + std::to_string(kIterations * 5 * 4), "a2c.n_steps=5",
      "train.seed=7"};
  {
    std::vector<std::string> args = {
        BinPath("dronerl"), "train",        "--serial", "--config",        ConfigPath("smoke.yaml"),
        "--run-dir",        dir / "serial", "--set",    "train.num_envs=4"};
    for (const auto& s : common) args.insert(args.end(), {"--set", s});
    ChildProcess serial(args, dir / "serial.out");
    ASSERT_EQ(serial.Wait(60000), 0);
  }
  {
    LocalCluster cluster(dir / "dist");
    std::filesystem::create_directories(dir / "dist");
    std::vector<std::string> sets = common;
    sets.push_back("cluster.min_workers=2");
    cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
    cluster.StartWorker(2);
    // The second worker joins after the first has its welcome, so ids (and env offsets)
    // follow the start order: worker 1 has global envs 0-1, worker 2 envs 2-3.
    ASSERT_TRUE(testing::WaitFor([&] { return cluster.Status().workers_size() == 1; }, 10000));
    cluster.StartWorker(2);
    ASSERT_EQ(cluster.learner().Wait(60000), 0) << cluster.LearnerLog();
  }
  const proto::Checkpoint serial = NewestCheckpoint(dir / "serial");
  const proto::Checkpoint dist = NewestCheckpoint(dir / "dist");
  EXPECT_EQ(serial.counters().iterations(), kIterations);
  EXPECT_EQ(dist.counters().iterations(), kIterations);
  EXPECT_EQ(dist.counters().env_steps(), serial.counters().env_steps());
  EXPECT_EQ(dist.counters().episodes(), serial.counters().episodes());
  ASSERT_EQ(dist.weights().params_size(), serial.weights().params_size());
  ASSERT_GT(serial.weights().params_size(), 1000);
  int differing = 0;
  for (int i = 0; i < serial.weights().params_size(); ++i)
    differing += serial.weights().params(i) != dist.weights().params(i);
  EXPECT_EQ(differing, 0) << "parameters differ between serial and distributed training";
  for (int i = 0; i < serial.weights().normalizer().mean_size(); ++i) {
    EXPECT_EQ(serial.weights().normalizer().mean(i), dist.weights().normalizer().mean(i));
    EXPECT_EQ(serial.weights().normalizer().var(i), dist.weights().normalizer().var(i));
  }
  ASSERT_EQ(serial.optimizer().second_size(), dist.optimizer().second_size());
  for (int i = 0; i < serial.optimizer().second_size(); ++i)
    ASSERT_EQ(serial.optimizer().second(i), dist.optimizer().second(i)) << i;
  // The weights really moved: training happened, so equality is not two copies of the
  // initialisation.
  EXPECT_GT(serial.optimizer().step(), kIterations - 1);
}

}  // namespace
}  // namespace dronerl
