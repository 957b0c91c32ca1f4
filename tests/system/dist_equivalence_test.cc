// Equivalence: with a fixed seed, the same total envs and no failures, a learner with two
// workers (over TCP loopback) ends with exactly serial mode's weights (all envs in one
// process, the update on one thread) after 30 iterations. Exact, not approximate: each env's
// RNG is seeded from its global index, the learner merges the barrier's rollouts into serial
// mode's batch layout and calls the same A2C update, the update's chunks are summed in an
// order that no thread count changes, and the weights travel as raw floats and doubles.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "common/rl/checkpoint.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::BinPath;
using testing::ConfigPath;
using testing::LocalCluster;
using testing::TempDir;

constexpr int kIterations = 30;
constexpr int kSteps = 5;

proto::Checkpoint NewestCheckpoint(const std::string& run_dir) {
  CheckpointStore store(run_dir + "/checkpoints", 3);
  proto::Checkpoint checkpoint;
  const auto path = store.LoadNewest(nullptr, &checkpoint);
  EXPECT_TRUE(path.has_value()) << "no checkpoint in " << run_dir;
  return checkpoint;
}

std::vector<std::string> CommonSets(int total_envs) {
  return {"train.total_env_steps=" + std::to_string(kIterations * kSteps * total_envs),
          "a2c.n_steps=" + std::to_string(kSteps), "train.seed=7"};
}

void RunSerial(const std::filesystem::path& run_dir, int envs,
               const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {BinPath("dronerl"),
                                   "train",
                                   "--serial",
                                   "--config",
                                   ConfigPath("smoke.yaml"),
                                   "--run-dir",
                                   run_dir,
                                   "--set",
                                   "train.num_envs=" + std::to_string(envs)};
  for (const auto& s : CommonSets(envs)) args.insert(args.end(), {"--set", s});
  for (const auto& s : extra) args.insert(args.end(), {"--set", s});
  ChildProcess serial(args, run_dir.string() + ".out");
  ASSERT_EQ(serial.Wait(60000), 0);
}

// A learner whose update runs on `learner_threads` threads and two workers of `envs` each
// (with `through_relay`, taking their weights from one dronerl-relay).
void RunDistributed(const std::filesystem::path& run_dir, int envs, int learner_threads,
                    const std::vector<std::string>& extra = {}, bool through_relay = false) {
  LocalCluster cluster(run_dir);
  std::filesystem::create_directories(run_dir);
  std::vector<std::string> sets = CommonSets(2 * envs);
  sets.push_back("cluster.min_workers=2");
  sets.push_back("cluster.learner_threads=" + std::to_string(learner_threads));
  sets.insert(sets.end(), extra.begin(), extra.end());
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  ChildProcess relay;
  std::vector<std::string> worker_flags;
  if (through_relay) {
    std::string error;
    const std::string endpoint_file = run_dir.string() + "/relay.endpoint";
    relay = ChildProcess(
        {BinPath("dronerl-relay"), "--learner-weights",
         EndpointFromRunDir(run_dir, "weights", &error), "--endpoint-file", endpoint_file},
        run_dir.string() + "/relay.out");
    std::string endpoint;
    ASSERT_TRUE(testing::WaitFor(
        [&] {
          std::ifstream(endpoint_file) >> endpoint;
          return !endpoint.empty();
        },
        10000));
    worker_flags = {"--weights-endpoint", endpoint};
  }
  cluster.StartWorker(envs, "train", worker_flags);
  // The second worker joins after the first has its welcome, so ids (and env offsets)
  // follow the start order: worker 1 has the first global envs, worker 2 the next.
  ASSERT_TRUE(testing::WaitFor([&] { return cluster.Status().workers_size() == 1; }, 10000));
  cluster.StartWorker(envs, "train", worker_flags);
  ASSERT_EQ(cluster.learner().Wait(60000), 0) << cluster.LearnerLog();
}

void ExpectSameTraining(const proto::Checkpoint& serial, const proto::Checkpoint& dist,
                        const std::string& what) {
  SCOPED_TRACE(what);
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

TEST(DistEquivalence, TwoWorkersEndWithSerialModesWeights) {
  TempDir dir;
  RunSerial(dir / "serial", 4);
  RunDistributed(dir / "dist", 2, 0);
  ExpectSameTraining(NewestCheckpoint(dir / "serial"), NewestCheckpoint(dir / "dist"),
                     "2 workers x 2 envs");
}

// Through a relay and with an emulated simulator's wait (jittered, per worker): the same bits
// again, since the relay passes the weights' bytes unchanged and the wait draws from no
// stream of the rollout.
TEST(DistEquivalence, ThroughARelayWithSimulatorLatencyEndWithSerialModesWeights) {
  TempDir dir;
  const std::vector<std::string> latency = {"env.sim_latency_ms=5", "env.sim_latency_jitter=0.5"};
  RunSerial(dir / "serial", 4, latency);
  RunDistributed(dir / "dist", 2, 0, latency, /*through_relay=*/true);
  ExpectSameTraining(NewestCheckpoint(dir / "serial"), NewestCheckpoint(dir / "dist"),
                     "2 workers x 2 envs through a relay, 5 ms latency");
  EXPECT_NE(testing::ReadFile(dir / "dist/relay.out").find("relay: 2 subscribers"),
            std::string::npos);
}

// 2 workers x 32 envs x 5 steps = 320 rows: five 64-row chunks, so the learner's threads
// really split the update; T = 1, 2, 3 and 4 all end with serial mode's one-thread bits.
TEST(DistEquivalence, AnyLearnerThreadCountEndsWithSerialModesWeights) {
  TempDir dir;
  RunSerial(dir / "serial", 64);
  const proto::Checkpoint serial = NewestCheckpoint(dir / "serial");
  for (int threads = 1; threads <= 4; ++threads) {
    const std::string name = "dist-" + std::to_string(threads);
    RunDistributed(dir / name, 32, threads);
    ExpectSameTraining(serial, NewestCheckpoint(dir / name),
                       std::to_string(threads) + " learner threads");
  }
}

// An asymmetric actor-critic (env.sensors.depth.critic_only): the workers act with an actor
// that reads the first 12 of 20 floats, from the actor-only broadcast, and the run still ends
// with serial mode's bits.
TEST(DistEquivalence, ACriticOnlyDepthGridEndsWithSerialModesWeights) {
  TempDir dir;
  const std::vector<std::string> grid = {"env.sensors.depth.width=4", "env.sensors.depth.height=2",
                                         "env.sensors.depth.critic_only=true"};
  RunSerial(dir / "serial", 4, grid);
  RunDistributed(dir / "dist", 2, 0, grid);
  const proto::Checkpoint serial = NewestCheckpoint(dir / "serial");
  EXPECT_EQ(serial.weights().architecture().obs_size(), 20);
  EXPECT_EQ(serial.weights().architecture().actor_obs_size(), 12);
  ExpectSameTraining(serial, NewestCheckpoint(dir / "dist"), "critic-only depth grid");
}

// best.pb of both runs: the same iteration, chosen by the same rate, with the same weights.
void ExpectSameBestCheckpoint(const std::filesystem::path& serial_dir,
                              const std::filesystem::path& dist_dir);

// A recurrent policy (network.recurrent): each worker carries its envs' states across
// rollouts and sends them with each rollout, the learner replays every env's sequence through
// time, and the run ends with serial mode's bits; the periodic checks, flown by the workers'
// recurrent actors beside training, choose the same best.pb.
TEST(DistEquivalence, ARecurrentPolicyEndsWithSerialModesWeightsAndBestCheckpoint) {
  TempDir dir;
  const std::vector<std::string> gru = {"network.hidden=[32]", "network.recurrent.kind=gru",
                                        "network.recurrent.size=16", "eval.every_iters=10",
                                        "eval.routes_during_training=10"};
  RunSerial(dir / "serial", 4, gru);
  RunDistributed(dir / "dist", 2, 0, gru);
  const proto::Checkpoint serial = NewestCheckpoint(dir / "serial");
  EXPECT_EQ(serial.weights().architecture().recurrent_kind(), "gru");
  ExpectSameTraining(serial, NewestCheckpoint(dir / "dist"), "a GRU policy");
  ExpectSameBestCheckpoint(dir / "serial", dir / "dist");
}

// A swarm (env.swarm.drones): each world's drones are rows of the rollout, each with its own
// RNG from its global index, so two workers of one swarm world each end with serial mode's two
// worlds' bits; the periodic checks fly swarms beside training and choose the same best.pb.
TEST(DistEquivalence, ASwarmEndsWithSerialModesWeightsAndBestCheckpoint) {
  TempDir dir;
  constexpr int kDrones = 4;
  const std::vector<std::string> swarm = {
      "env.swarm.drones=" + std::to_string(kDrones), "env.sensors.neighbours=2",
      "train.total_env_steps=" + std::to_string(kIterations * kSteps * 2 * kDrones),
      "eval.every_iters=10", "eval.routes_during_training=8"};
  RunSerial(dir / "serial", 2, swarm);
  RunDistributed(dir / "dist", 1, 0, swarm);
  const proto::Checkpoint serial = NewestCheckpoint(dir / "serial");
  EXPECT_EQ(serial.weights().architecture().obs_size(), 12 + 12);  // 2 neighbours x 6 floats
  ExpectSameTraining(serial, NewestCheckpoint(dir / "dist"), "a swarm of 4 drones per world");
  ExpectSameBestCheckpoint(dir / "serial", dir / "dist");
}

void ExpectSameBestCheckpoint(const std::filesystem::path& serial_dir,
                              const std::filesystem::path& dist_dir) {
  proto::Checkpoint serial, dist;
  ASSERT_TRUE(ReadCheckpointFile(serial_dir / "checkpoints/best.pb", &serial).ok());
  ASSERT_TRUE(ReadCheckpointFile(dist_dir / "checkpoints/best.pb", &dist).ok());
  EXPECT_EQ(dist.counters().iterations(), serial.counters().iterations());
  EXPECT_EQ(dist.counters().best_eval_rate(), serial.counters().best_eval_rate());
  ASSERT_EQ(dist.weights().params_size(), serial.weights().params_size());
  for (int i = 0; i < serial.weights().params_size(); ++i)
    ASSERT_EQ(serial.weights().params(i), dist.weights().params(i)) << i;
}

// The periodic check flies beside distributed training and in serial mode's loop, yet both
// check the same iterations with the same weights, and none is skipped: best.pb is the same
// checkpoint, chosen by the same rate, in both modes.
TEST(DistEquivalence, PeriodicChecksChooseSerialModesBestCheckpoint) {
  TempDir dir;
  const std::vector<std::string> checks = {"eval.every_iters=5", "eval.routes_during_training=10"};
  RunSerial(dir / "serial", 4, checks);
  RunDistributed(dir / "dist", 2, 0, checks);
  ExpectSameBestCheckpoint(dir / "serial", dir / "dist");
  // Every check ran: 30 iterations / 5 = 6, in both modes (the last one before the stop).
  std::ifstream csv(dir / "serial/greedy_eval.csv");
  std::string line;
  int serial_checks = -1;  // the header
  while (std::getline(csv, line)) ++serial_checks;
  EXPECT_EQ(serial_checks, kIterations / 5);
  std::ifstream log(dir / "dist/learner.out");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("check 6)"), std::string::npos) << text;
  EXPECT_EQ(text.find("check 7)"), std::string::npos) << text;
}

// The checks' outcomes without their wall-clock column: env_steps, version and the rates.
std::string CheckOutcomes(const std::filesystem::path& csv_path) {
  std::ifstream csv(csv_path);
  std::string out, line;
  while (std::getline(csv, line)) {
    const auto first = line.find(','), second = line.find(',', first + 1);
    out += line.substr(0, first) + line.substr(second) + "\n";
  }
  return out;
}

// With eval.sample_actions the checks draw the policy's actions: the workers' check beside
// training and serial mode's own fly each route alike (the same best.pb), and not as the
// greedy checks do.
TEST(DistEquivalence, SampledChecksChooseTheSameBestCheckpointInBothModes) {
  TempDir dir;
  std::vector<std::string> checks = {"eval.every_iters=5", "eval.routes_during_training=10"};
  RunSerial(dir / "greedy", 4, checks);
  checks.push_back("eval.sample_actions=true");
  RunSerial(dir / "serial", 4, checks);
  RunDistributed(dir / "dist", 2, 0, checks);
  ExpectSameBestCheckpoint(dir / "serial", dir / "dist");
  const std::string sampled = CheckOutcomes(dir / "serial/greedy_eval.csv");
  EXPECT_EQ(std::count(sampled.begin(), sampled.end(), '\n'), 1 + kIterations / 5);
  EXPECT_NE(sampled, CheckOutcomes(dir / "greedy/greedy_eval.csv"));
}

}  // namespace
}  // namespace dronerl
