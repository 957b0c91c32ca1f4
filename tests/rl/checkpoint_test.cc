// Checkpoint files on a real disk: round trip, the last K kept, nothing half-written left,
// truncated / corrupt / other-architecture files refused with the previous good one used.
#include "common/rl/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/config/options_yaml.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/policy_weights.h"
#include "common/rl/training_state.h"

namespace dronerl {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  fs::path dir = fs::path(::testing::TempDir()) / ("dronerl_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

proto::Checkpoint SampleCheckpoint(const A2CLearner& learner, int64_t iterations) {
  EpisodeWindow window(4);
  window.Add(12.5, Outcome::kSuccess);
  window.Add(-3.0, Outcome::kCollision);
  TrainingCounters counters{iterations, 2, 1.5, 0.625};
  return MakeCheckpoint(learner, counters, window, "rng-state", "config: yaml");
}

A2CLearner MakeLearner(std::vector<int> hidden = {64, 64}) {
  NetworkOptions net;
  net.hidden = std::move(hidden);
  return A2CLearner(net, A2COptions{}, ShapeFor(net, 12, 6), 1, 1000);
}

TEST(CheckpointTest, RoundTripKeepsLastKAndLeavesNoTemporaryFiles) {
  const fs::path dir = FreshDir("roundtrip");
  A2CLearner learner = MakeLearner();
  CheckpointStore store(dir, 2);
  for (int it = 1; it <= 4; ++it) store.Write(SampleCheckpoint(learner, it * 10), it * 10);
  const auto files = store.List();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "checkpoint-000000000040.pb");
  EXPECT_EQ(files[1].filename(), "checkpoint-000000000030.pb");
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().extension(), ".pb") << entry.path();

  proto::Checkpoint loaded;
  ASSERT_TRUE(ReadCheckpointFile(files[0], &loaded).ok());
  EXPECT_EQ(loaded.counters().iterations(), 40);
  EXPECT_EQ(loaded.collector_rng(), "rng-state");
  EXPECT_TRUE(CheckCheckpointFits(loaded, learner).ok());
  A2CLearner restored = MakeLearner({64, 64});
  TrainingCounters counters;
  EpisodeWindow window(4);
  RestoreCheckpoint(loaded, &restored, &counters, &window);
  EXPECT_EQ(counters.iterations, 40);
  EXPECT_EQ(counters.best_eval_rate, 0.625);  // a resumed run keeps its best.pb's rate
  EXPECT_EQ(window.size(), 2);
  EXPECT_DOUBLE_EQ(window.success_rate(), 0.5);
  EXPECT_TRUE(std::equal(restored.net().params().begin(), restored.net().params().end(),
                         learner.net().params().begin()));
}

TEST(CheckpointTest, TruncatedAndCorruptFilesAreRefusedAndThePreviousOneUsed) {
  const fs::path dir = FreshDir("corrupt");
  A2CLearner learner = MakeLearner();
  CheckpointStore store(dir, 5);
  store.Write(SampleCheckpoint(learner, 1), 1);
  const fs::path second = store.Write(SampleCheckpoint(learner, 2), 2);
  const fs::path third = store.Write(SampleCheckpoint(learner, 3), 3);
  // Truncate the newest, flip one byte in the middle of the second.
  fs::resize_file(third, fs::file_size(third) / 2);
  {
    std::fstream f(second, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(second) / 2));
    char c;
    f.read(&c, 1);
    f.seekp(static_cast<std::streamoff>(fs::file_size(second) / 2));
    c ^= 0x5a;
    f.write(&c, 1);
  }
  proto::Checkpoint out;
  EXPECT_FALSE(ReadCheckpointFile(third, &out).ok());
  const Status corrupt = ReadCheckpointFile(second, &out);
  EXPECT_EQ(corrupt.code(), Status::Code::kCorruption);
  EXPECT_NE(corrupt.message().find("corrupt"), std::string::npos);
  const auto chosen = store.LoadNewest(nullptr, &out);
  ASSERT_TRUE(chosen.has_value());
  EXPECT_EQ(chosen->filename(), "checkpoint-000000000001.pb");
  EXPECT_EQ(out.counters().iterations(), 1);
}

TEST(CheckpointTest, OtherArchitectureIsRefusedWithAClearReason) {
  const fs::path dir = FreshDir("arch");
  A2CLearner small = MakeLearner({32});
  A2CLearner configured = MakeLearner();
  CheckpointStore store(dir, 3);
  store.Write(SampleCheckpoint(configured, 1), 1);
  store.Write(SampleCheckpoint(small, 2), 2);
  proto::Checkpoint out;
  ASSERT_TRUE(ReadCheckpointFile(store.List()[0], &out).ok());
  const Status reason = CheckCheckpointFits(out, configured);
  EXPECT_EQ(reason.code(), Status::Code::kMismatch);
  EXPECT_NE(reason.message().find("architecture"), std::string::npos) << reason.ToString();
  const auto chosen = store.LoadNewest(
      [&](const proto::Checkpoint& c) { return CheckCheckpointFits(c, configured); }, &out);
  ASSERT_TRUE(chosen.has_value());
  EXPECT_EQ(out.counters().iterations(), 1);
}

// The env section of a run's saved config, the part a checkpoint's check reads.
struct SavedEnv {
  EnvOptions env;
  template <class V>
  void Visit(V& v) {
    v.Section("env", env);
  }
};

EnvOptions EnvOf(const std::string& path, const std::vector<std::string>& overrides = {}) {
  return LoadOptionsSection<EnvOptions>(path, "env", overrides);
}

// A checkpoint's policy reads the observation of its run's sensor suite: a config with another
// suite, even one of the same size, is refused naming both layouts.
TEST(CheckpointTest, AnotherSensorSuiteIsRefusedWithBothLayouts) {
  const std::string sensors5 = std::string(DRONERL_SOURCE_DIR) + "/configs/sensors5.yaml";
  const EnvOptions five = EnvOf(sensors5);
  const A2CLearner learner = MakeLearner();
  EpisodeWindow window(1);
  const proto::Checkpoint c =
      MakeCheckpoint(learner, TrainingCounters{}, window, "rng", OptionsToYaml(SavedEnv{five}));
  EXPECT_TRUE(CheckCheckpointObservation(c, five).ok());
  EXPECT_TRUE(CheckCheckpointObservation(c, EnvOf(sensors5, {"env.sensors.noise=false"}))
                  .ok());  // noise and range limits are the world's, not the layout's
  const Status paper = CheckCheckpointObservation(c, EnvOptions{});
  EXPECT_EQ(paper.code(), Status::Code::kMismatch);
  EXPECT_NE(paper.message().find("env.sensors.range"), std::string::npos) << paper.ToString();
  EXPECT_NE(paper.message().find("range.left"), std::string::npos) << paper.ToString();
  EnvOptions turned = five;
  turned.sensors.range[3] = {"down", {0, 0, -1}};
  EXPECT_EQ(CheckCheckpointObservation(c, turned).code(), Status::Code::kMismatch);
  turned = five;
  turned.sensors.range[2].direction = {0.6, 0.8, 0};  // same names, another direction
  EXPECT_EQ(CheckCheckpointObservation(c, turned).code(), Status::Code::kMismatch);
  EnvOptions history = five;
  history.sensors.history = 2;
  EXPECT_EQ(CheckCheckpointObservation(c, history).code(), Status::Code::kMismatch);
  // A cartpole run is another env altogether; a checkpoint without a saved config is judged
  // by its sizes alone.
  EnvOptions cartpole;
  cartpole.kind = "cartpole";
  EXPECT_NE(CheckCheckpointObservation(c, cartpole).message().find("cartpole"), std::string::npos);
  const proto::Checkpoint bare = MakeCheckpoint(learner, TrainingCounters{}, window, "rng", "");
  EXPECT_TRUE(CheckCheckpointObservation(bare, EnvOptions{}).ok());
}

TEST(CheckpointTest, NonFiniteWeightsAreNeverSaved) {
  const fs::path dir = FreshDir("nonfinite");
  A2CLearner learner = MakeLearner();
  proto::Checkpoint c = SampleCheckpoint(learner, 1);
  c.mutable_weights()->set_params(3, std::numeric_limits<float>::infinity());
  CheckpointStore store(dir, 3);
  EXPECT_THROW(store.Write(c, 1), std::invalid_argument);
  EXPECT_TRUE(store.List().empty());
}

TEST(CheckpointTest, NotACheckpointIsRefused) {
  const fs::path dir = FreshDir("garbage");
  { std::ofstream(dir / "checkpoint-000000000007.pb") << "this is not a checkpoint at all"; }
  CheckpointStore store(dir, 3);
  proto::Checkpoint out;
  EXPECT_FALSE(store.LoadNewest(nullptr, &out).has_value());
}

}  // namespace
}  // namespace dronerl

namespace dronerl {
namespace {

// Broadcasts carry the actor only: a snapshot from them acts exactly as one from the full
// weights, knows it has no critic, and a count that fits neither form is refused.
TEST(PolicyWeightsTest, ActorOnlyWeightsActAsTheFullOnes) {
  const A2CLearner learner = MakeLearner();
  const proto::PolicyWeights full = ToProto(learner.net(), learner.normalizer(), learner.version());
  const proto::PolicyWeights actor =
      ToProto(learner.net(), learner.normalizer(), learner.version(), /*actor_only=*/true);
  EXPECT_EQ(static_cast<size_t>(actor.params_size()), learner.net().actor().param_count());
  EXPECT_LT(actor.ByteSizeLong() * 19, full.ByteSizeLong() * 10);  // about half the bytes
  PolicySnapshot from_full, from_actor;
  ASSERT_TRUE(FromProto(full, &from_full).ok());
  ASSERT_TRUE(FromProto(actor, &from_actor).ok());
  EXPECT_TRUE(from_full.has_critic);
  EXPECT_FALSE(from_actor.has_critic);
  const MatrixRM obs = MatrixRM::Random(5, 12);
  MatrixRM a, b;
  from_full.net.Logits(obs, &a);
  from_actor.net.Logits(obs, &b);
  EXPECT_EQ(a, b);
  // Decoding again into a used snapshot reuses it and gives the same result.
  ASSERT_TRUE(FromProto(actor, &from_full).ok());
  from_full.net.Logits(obs, &a);
  EXPECT_EQ(a, b);
  proto::PolicyWeights broken = actor;
  broken.set_actor_only(false);  // an actor's count claimed as both networks
  proto::Checkpoint from_broadcast = SampleCheckpoint(learner, 10);
  *from_broadcast.mutable_weights() = actor;  // never a resumable checkpoint
  EXPECT_NE(CheckCheckpointFits(from_broadcast, learner).message().find("actor only"),
            std::string::npos);
  PolicySnapshot untouched;
  EXPECT_NE(FromProto(broken, &untouched).message().find("parameters"), std::string::npos);
  EXPECT_EQ(untouched.net.param_count(), 0u);
}

// An actor that reads a prefix of the observation (a critic-only depth grid) keeps its shape
// through the wire: the broadcast holds the narrow actor, a worker configured for the full-width
// actor refuses it, and a prefix longer than the observation is refused.
TEST(PolicyWeightsTest, APrefixActorKeepsItsShapeAndIsRefusedWhereItDoesNotFit) {
  NetworkOptions net;
  const NetworkShape shape = ShapeFor(net, 20, 6, 12);
  A2CLearner learner(net, A2COptions{}, shape, 1, 1000);
  const proto::PolicyWeights actor =
      ToProto(learner.net(), learner.normalizer(), learner.version(), /*actor_only=*/true);
  EXPECT_EQ(actor.architecture().actor_obs_size(), 12);
  EXPECT_EQ(static_cast<size_t>(actor.params_size()), ActorCritic::ActorParamCount(shape));
  PolicySnapshot snapshot;
  ASSERT_TRUE(FromProto(actor, &snapshot, &shape).ok());
  EXPECT_EQ(snapshot.net.shape(), shape);
  EXPECT_EQ(snapshot.net.actor().in_size(), 12);
  const NetworkShape full = ShapeFor(net, 20, 6);
  const Status other = FromProto(actor, &snapshot, &full);
  EXPECT_FALSE(other.ok());
  EXPECT_NE(other.message().find("(actor 12)"), std::string::npos) << other.message();
  // A full-width actor's weights say nothing of a prefix: the field stays 0 on the wire.
  EXPECT_EQ(ToProto(MakeLearner().net(), learner.normalizer(), 0).architecture().actor_obs_size(),
            0);
  proto::PolicyWeights too_long = actor;
  too_long.mutable_architecture()->set_actor_obs_size(21);
  EXPECT_NE(FromProto(too_long, &snapshot).message().find("actor_obs_size"), std::string::npos);
}

}  // namespace
}  // namespace dronerl
