// a2c.max_abs_observation at a real learner process: a joined peer's rollout holding a finite
// but huge observation is a bad message (counted, dropped, the peer logged once), one within
// the bound is not; status reports skipped_updates.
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

TEST(ObservationBound, HugeObservationsAreBadMessagesAtTheLearner) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"),
                       {"train.max_wall_s=60", "a2c.n_steps=5", "a2c.max_abs_observation=1000",
                        "cluster.min_workers=2"});  // never trains: the peer's rollouts only
  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Hello(2, wire::ROLE_TRAIN, "bound-test")) << "no welcome";

  const uint32_t before = cluster.Status().bad_messages();
  wire::Envelope within = SmallRollout(999.0f), beyond = SmallRollout(1e6f);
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
