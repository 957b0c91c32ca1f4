// The learner's one rollout check, at a real learner process: a joined peer's rollout is
// decoded against the shape the learner expects of it (the env count it joined with, the run's
// n_steps), so one of another shape is a bad message (counted, dropped, the reason logged once
// per peer) and one of the right shape is taken (the peer's env steps count it).
#include <gtest/gtest.h>

#include <zmq.hpp>

#include "common/wire/wire.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::LocalCluster;
using testing::RawPeer;
using testing::SmallRollout;
using testing::TempDir;
using testing::WaitFor;

TEST(RolloutShape, AMembersRolloutOfAnotherShapeIsABadMessage) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"),
                       {"train.max_wall_s=60", "a2c.n_steps=5",
                        "cluster.min_workers=2"});  // never trains: the peer's rollouts only
  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Hello(2, wire::ROLE_TRAIN, "shape-test")) << "no welcome";

  const uint32_t before = cluster.Status().bad_messages();
  wire::Envelope more_envs = SmallRollout(), fewer_steps = SmallRollout(), right = SmallRollout();
  more_envs.mutable_rollout()->set_num_envs(3);   // it joined with 2
  fewer_steps.mutable_rollout()->set_n_steps(4);  // within the limits, not the run's 5
  ASSERT_TRUE(peer.Send(more_envs));
  ASSERT_TRUE(peer.Send(fewer_steps));
  ASSERT_TRUE(peer.Send(right));
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().bad_messages() >= before + 2; }, 5000));
  ASSERT_TRUE(WaitFor(
      [&] {
        const wire::StatusReport s = cluster.Status();
        return s.workers_size() == 1 && s.workers(0).env_steps() == 10;
      },
      5000))
      << "the rollout of the right shape was not taken";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const wire::StatusReport status = cluster.Status();
  EXPECT_EQ(status.bad_messages(), before + 2) << "only the two of another shape are bad";
  EXPECT_EQ(status.workers(0).env_steps(), 10);
  EXPECT_NE(cluster.LearnerLog().find("rollout.num_envs 3, expected 2"), std::string::npos)
      << cluster.LearnerLog();
  EXPECT_TRUE(cluster.learner().running());
}

}  // namespace
}  // namespace dronerl
