// a2c.max_abs_observation at a real learner process: a joined peer's rollout holding a finite
// but huge observation is a bad message (counted, dropped, the peer logged once), one within
// the bound is not; status reports skipped_updates.
#include <gtest/gtest.h>

#include <zmq.hpp>

#include "common/net/wire.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::LocalCluster;
using testing::RawPeer;
using testing::TempDir;
using testing::WaitFor;

wire::Envelope RolloutWithObservation(float value) {
  Rollout r;
  r.num_envs = 2;
  r.n_steps = 5;
  r.obs_size = 12;
  r.obs.assign(2 * 5 * 12, 0.5f);
  r.obs[7] = value;
  r.actions.assign(10, 1);
  r.rewards.assign(10, 0.1f);
  r.terminated.assign(10, 0);
  r.truncated.assign(10, 0);
  r.last_obs.assign(2 * 12, 0.5f);
  wire::Envelope envelope;
  RolloutToWire(r, envelope.mutable_rollout());
  return envelope;
}

TEST(ObservationBound, HugeObservationsAreBadMessagesAtTheLearner) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"),
                       {"train.max_wall_s=60", "a2c.n_steps=5", "a2c.max_abs_observation=1000",
                        "cluster.min_workers=2"});  // never trains: the peer's rollouts only
  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Hello(2, wire::ROLE_TRAIN, "bound-test")) << "no welcome";

  const uint32_t before = cluster.Status().bad_messages();
  wire::Envelope within = RolloutWithObservation(999.0f), beyond = RolloutWithObservation(1e6f);
  ASSERT_TRUE(peer.Send(within));
  ASSERT_TRUE(peer.Send(beyond));
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().bad_messages() >= before + 1; }, 5000));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const wire::StatusReport status = cluster.Status();
  EXPECT_EQ(status.bad_messages(), before + 1) << "only the huge observation is bad";
  EXPECT_EQ(status.skipped_updates(), 0);
  EXPECT_NE(cluster.LearnerLog().find("a2c.max_abs_observation"), std::string::npos)
      << cluster.LearnerLog();
}

}  // namespace
}  // namespace dronerl
