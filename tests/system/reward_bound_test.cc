// a2c.max_abs_reward at a real learner process: a training peer that keeps sending rollouts
// with finite but huge rewards (1e30), tagged with the learner's current version, beside a real
// worker. Before the bound every one of them was accepted into the update (here, on smoke.yaml,
// trained on rather than skipped: the peer's env_steps grew with the worker's); now each is a
// bad message, the peer falls out of the barrier as lagging, and the real worker's iterations
// train on with no update skipped.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <zmq.hpp>

#include "common/wire/wire.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::LocalCluster;
using testing::RawPeer;
using testing::TempDir;

wire::Envelope RolloutWithRewards(float reward, uint64_t version) {
  Rollout r;
  r.num_envs = 2;
  r.n_steps = 5;
  r.obs_size = 12;
  r.policy_version = version;
  r.obs.assign(2 * 5 * 12, 0.5f);
  r.actions.assign(10, 1);
  r.rewards.assign(10, reward);
  r.terminated.assign(10, 0);
  r.truncated.assign(10, 0);
  r.last_obs.assign(2 * 12, 0.5f);
  wire::Envelope envelope;
  RolloutToWire(r, envelope.mutable_rollout());
  return envelope;
}

TEST(RewardBound, HugeRewardsAreBadMessagesAndTrainingGoesOn) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(
      ConfigPath("smoke.yaml"),
      {"train.max_wall_s=60", "train.total_env_steps=1000000000", "a2c.n_steps=5",
       "cluster.min_workers=2", "cluster.barrier_timeout_ms=300", "eval.every_iters=0"});
  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Hello(2, wire::ROLE_TRAIN, "reward-test")) << "no welcome";
  cluster.StartWorker(2);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  uint32_t last_version = ~0u;
  while (std::chrono::steady_clock::now() < end) {
    const wire::StatusReport s = cluster.Status();
    if (s.policy_version() != last_version) {
      last_version = s.policy_version();
      ASSERT_TRUE(peer.Send(RolloutWithRewards(1e30f, last_version)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const wire::StatusReport status = cluster.Status();
  EXPECT_EQ(status.skipped_updates(), 0) << status.DebugString();
  for (const auto& w : status.workers())
    if (w.host() == "reward-test")
      EXPECT_EQ(w.env_steps(), 0) << "a rollout of huge rewards was accepted";
  EXPECT_GE(status.bad_messages(), 1u);
  EXPECT_GE(status.iteration(), 20u) << "training did not go on beside the peer";
  EXPECT_NE(cluster.LearnerLog().find("a2c.max_abs_reward"), std::string::npos)
      << cluster.LearnerLog();
}

}  // namespace
}  // namespace dronerl
