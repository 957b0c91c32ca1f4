// Serial training end to end in temporary run directories: the smoke config on the real drone
// world, --resume continuing counters and the learning curve, and refusals at start-up.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"
#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "common/rl/policy_weights.h"
#include "common/rl/training_progress.h"
#include "common/sim/env_factory.h"
#include "learner/serial_trainer.h"
#include "learner/training_session.h"

namespace dronerl {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  fs::path dir = fs::path(::testing::TempDir()) / ("dronerl_" + name);
  fs::remove_all(dir);
  return dir;
}

int CountLines(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

const std::string kSmoke = std::string(DRONERL_SOURCE_DIR) + "/configs/smoke.yaml";

// A skipped update keeps the weights and their version, but the round the barrier and the
// broadcasts count still advances: its rollouts are spent, and workers roll once per new
// round, so a learner whose round stood still would wait for rollouts that never come.
TEST(SerialTrainTest, ASkippedUpdateKeepsTheWeightsVersionButAdvancesTheRound) {
  const fs::path dir = FreshDir("skipped_round");
  const Config config = LoadConfig(kSmoke);
  TrainingSession session(config, dir.string(), false, 1);
  Rollout r;
  r.num_envs = 2;
  r.n_steps = 3;
  r.obs_size = session.obs_size();
  r.obs.assign(6 * static_cast<size_t>(r.obs_size), 0.5f);
  r.actions.assign(6, 1);
  r.rewards.assign(6, 1.0f);
  r.terminated.assign(6, 0);
  r.truncated.assign(6, 0);
  r.last_obs.assign(2 * static_cast<size_t>(r.obs_size), 0.25f);
  session.Update(r);
  ASSERT_EQ(session.learner().version(), 1u);
  ASSERT_EQ(session.version(), 1u);
  Rollout bad = r;
  bad.rewards[2] = std::numeric_limits<float>::quiet_NaN();
  session.Update(bad);
  EXPECT_EQ(session.skipped_updates(), 1);
  EXPECT_EQ(session.learner().version(), 1u);  // the weights did not change
  EXPECT_EQ(session.version(), 2u);            // the next round's broadcast is new
  EXPECT_EQ(session.weights().version(), 2u);
  session.Update(r);
  EXPECT_EQ(session.learner().version(), 2u);
  EXPECT_EQ(session.version(), 3u);
}

TEST(SerialTrainTest, SmokeConfigTrainsTheDroneAndWritesTheRunDirectory) {
  const fs::path dir = FreshDir("smoke");
  const Config config = LoadConfig(
      kSmoke, {"train.log_every_s=0.01", "eval.every_iters=50", "eval.routes_during_training=8"});
  const TrainResult result = RunSerialTraining(config, {dir.string(), false});
  EXPECT_EQ(result.stop_reason, "total_env_steps");
  EXPECT_GE(result.env_steps, config.train.total_env_steps);
  EXPECT_GT(result.episodes, 0);
  EXPECT_TRUE(fs::exists(dir / "config.yaml"));
  EXPECT_TRUE(fs::exists(dir / "train.log"));
  EXPECT_GT(CountLines(dir / "metrics.csv"), 1);
  // Greedy validation on training routes: one row per 50 iterations, and a best checkpoint.
  EXPECT_EQ(CountLines(dir / "greedy_eval.csv"), 1 + result.iterations / 50);
  EXPECT_TRUE(fs::exists(dir / "checkpoints" / "best.pb"));
  std::ifstream metrics(dir / "metrics.csv");
  std::string header;
  std::getline(metrics, header);
  EXPECT_EQ(header, MetricsCsv::kHeader);
  // The saved config reloads to the same config.
  std::ifstream saved(dir / "config.yaml");
  std::stringstream text;
  text << saved.rdbuf();
  EXPECT_EQ(ConfigToYaml(ParseConfig(text.str(), "config.yaml")), ConfigToYaml(config));
  // Its checkpoint flies as a policy.
  proto::Checkpoint checkpoint;
  ASSERT_TRUE(ReadCheckpointFile(result.last_checkpoint, &checkpoint).ok());
  auto policy = std::make_shared<PolicySnapshot>();
  ASSERT_TRUE(FromProto(checkpoint.weights(), policy.get()).ok());
  const std::vector<int> ids = {0, 1, 2, 3, 4, 5};
  const auto world = SharedWorld(config.env);
  auto make = [&] { return std::make_unique<PolicyAgent>(policy); };
  const auto one = FlyRoutes(world, "eval", ids, 1, make);
  const auto two = FlyRoutes(world, "eval", ids, 2, make);
  for (size_t i = 0; i < ids.size(); ++i) {  // same routes, same noise: same flights
    EXPECT_EQ(one[i].outcome, two[i].outcome);
    EXPECT_EQ(one[i].steps, two[i].steps);
    EXPECT_EQ(one[i].route, static_cast<int>(i));
  }
}

TEST(SerialTrainTest, ResumeContinuesCountersAndTheLearningCurve) {
  const fs::path dir = FreshDir("resume");
  const std::string cartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";
  const Config first =
      LoadConfig(cartpole, {"train.total_env_steps=4000", "train.log_every_s=0.001"});
  const TrainResult a = RunSerialTraining(first, {dir.string(), false});
  const int rows_before = CountLines(dir / "metrics.csv");
  const Config second =
      LoadConfig(cartpole, {"train.total_env_steps=8000", "train.log_every_s=0.001"});
  const TrainResult b = RunSerialTraining(second, {dir.string(), true});
  EXPECT_EQ(a.env_steps, 4000);
  EXPECT_EQ(b.env_steps, 8000);
  EXPECT_EQ(b.iterations, 2 * a.iterations);
  EXPECT_GE(b.episodes, a.episodes);
  EXPECT_GE(b.wall_s, a.wall_s);
  const int rows_after = CountLines(dir / "metrics.csv");
  EXPECT_GT(rows_after, rows_before);  // appended, one header
  std::ifstream metrics(dir / "metrics.csv");
  int headers = 0;
  for (std::string line; std::getline(metrics, line);) headers += line.rfind("env_steps,", 0) == 0;
  EXPECT_EQ(headers, 1);
}

TEST(SerialTrainTest, ResumeFallsBackPastACorruptNewestCheckpoint) {
  const fs::path dir = FreshDir("resume_corrupt");
  const std::string cartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";
  const Config config =
      LoadConfig(cartpole, {"train.total_env_steps=4000", "train.checkpoint_every_iters=50"});
  RunSerialTraining(config, {dir.string(), false});
  CheckpointStore store(dir / "checkpoints", 3);
  const auto files = store.List();
  ASSERT_GE(files.size(), 2u);
  fs::resize_file(files[0], 10);
  const Config more = LoadConfig(cartpole, {"train.total_env_steps=6000"});
  const TrainResult resumed = RunSerialTraining(more, {dir.string(), true});
  EXPECT_EQ(resumed.env_steps, 6000);
}

TEST(SerialTrainTest, StartUpRefusals) {
  const std::string cartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";
  // --resume with nothing to resume from.
  const fs::path empty = FreshDir("nothing");
  EXPECT_THROW(RunSerialTraining(LoadConfig(cartpole), {empty.string(), true}), std::runtime_error);
  // A run whose checkpoints are of another architecture cannot be resumed.
  const fs::path dir = FreshDir("other_arch");
  RunSerialTraining(LoadConfig(cartpole, {"train.total_env_steps=400"}), {dir.string(), false});
  EXPECT_THROW(
      RunSerialTraining(LoadConfig(cartpole, {"network.hidden=[32]"}), {dir.string(), true}),
      std::runtime_error);
  // A policy that does not fit the drone is refused before it flies.
  ActorCritic cartpole_net(NetworkShape{4, 2, {8}, Activation::kTanh});
  auto policy =
      std::make_shared<PolicySnapshot>(PolicySnapshot{cartpole_net, RunningNorm(4, true, 10.0), 0});
  EXPECT_THROW(PolicyAgent agent(policy), std::invalid_argument);
}

// A run trained with one sensor suite resumes only with it: another suite of the same size
// (the network would fit) and the paper's (it would not) are both refused, naming why.
TEST(SerialTrainTest, ResumeRefusesAnotherSensorSuite) {
  const fs::path dir = FreshDir("resume_suite");
  const std::string five =
      "env.sensors.range=[{name: front, direction: [1, 0, 0]}, "
      "{name: bottom, direction: [0, 0, -1]}, {name: left, direction: "
      "[0, 1, 0]}, {name: right, direction: [0, -1, 0]}, {name: up, "
      "direction: [0, 0, 1]}]";
  RunSerialTraining(LoadConfig(kSmoke, {five, "train.total_env_steps=400"}), {dir.string(), false});
  const std::string turned =
      "env.sensors.range=[{name: front, direction: [1, 0, 0]}, "
      "{name: bottom, direction: [0, 0, -1]}, {name: left, direction: "
      "[0, 1, 0]}, {name: right, direction: [0, -1, 0]}, {name: back, "
      "direction: [-1, 0, 0]}]";
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{turned}, std::vector<std::string>{}}) {
    try {
      RunSerialTraining(LoadConfig(kSmoke, sets), {dir.string(), true});
      ADD_FAILURE() << "resumed with another suite";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--resume"), std::string::npos) << what;
      EXPECT_NE(what.find("env.sensors.range"), std::string::npos) << what;
      EXPECT_NE(what.find("range.up"), std::string::npos) << what;  // the trained suite
    }
  }
  const TrainResult same = RunSerialTraining(
      LoadConfig(kSmoke, {five, "train.total_env_steps=800"}), {dir.string(), true});
  EXPECT_EQ(same.env_steps, 800);
}

TEST(SerialTrainTest, HeldOutTownsAreNeverTrainedOn) {
  for (const std::string& set :
       {std::string("env.town.seed=1000000"), std::string("env.town.train_seeds=[5, 1000003]")}) {
    const fs::path dir = FreshDir("held_out");
    try {
      RunSerialTraining(LoadConfig(kSmoke, {set}), {dir.string(), false});
      ADD_FAILURE() << set << " trained";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("held out"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "checkpoints")) << set;  // refused before touching the run
  }
}

TEST(SerialTrainTest, TrainsAcrossTownsWithHistory) {
  const fs::path dir = FreshDir("towns");
  const Config config = LoadConfig(
      kSmoke, {"env.town.train_seeds=[2, 6]", "env.sensors.history=2", "eval.every_iters=20",
               "eval.routes_during_training=10", "env.routes.train_routes=30"});
  const TrainResult result = RunSerialTraining(config, {dir.string(), false});
  EXPECT_GE(result.env_steps, 4000);
  proto::Checkpoint checkpoint;
  ASSERT_TRUE(ReadCheckpointFile(result.last_checkpoint, &checkpoint).ok());
  EXPECT_EQ(checkpoint.weights().architecture().obs_size(), 24);
}

}  // namespace
}  // namespace dronerl

namespace dronerl {
namespace {

// Serial mode waits env.sim_latency_ms per decision step of its batch, as a worker does, and
// trains the same weights as without the wait.
TEST(SerialTrainTest, SimulatorLatencyWaitsPerDecisionStepAndChangesNoWeight) {
  const std::string cartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";
  // 8 envs x 5 steps: 10 iterations, 50 decision steps.
  const std::vector<std::string> sets = {"train.total_env_steps=400", "eval.every_iters=0"};
  std::vector<std::string> slow_sets = sets;
  slow_sets.push_back("env.sim_latency_ms=20");
  const fs::path plain_dir = FreshDir("latency_plain"), slow_dir = FreshDir("latency_slow");
  const TrainResult plain =
      RunSerialTraining(LoadConfig(cartpole, sets), {plain_dir.string(), false});
  const TrainResult slow =
      RunSerialTraining(LoadConfig(cartpole, slow_sets), {slow_dir.string(), false});
  ASSERT_EQ(slow.iterations, 10);
  EXPECT_GE(slow.wall_s, 50 * 0.020);
  EXPECT_LT(slow.wall_s, 8 * 50 * 0.020) << "one wait per decision step, not per env";
  proto::Checkpoint a, b;
  ASSERT_TRUE(ReadCheckpointFile(plain.last_checkpoint, &a).ok());
  ASSERT_TRUE(ReadCheckpointFile(slow.last_checkpoint, &b).ok());
  EXPECT_EQ(a.weights().SerializeAsString(), b.weights().SerializeAsString());
  EXPECT_EQ(a.collector_rng(), b.collector_rng());
}

}  // namespace
}  // namespace dronerl
