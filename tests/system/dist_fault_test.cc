// Faults with real processes on loopback: bad messages of every kind are counted and dropped
// while training goes on with bounded memory; a worker killed with SIGKILL or stopped with
// SIGSTOP is dropped from the barrier within a second or two; a late worker joins; a learner
// killed and restarted with --resume gets its workers back and continues its counters.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <zmq.hpp>

#include "common/base/resident_memory.h"
#include "common/net/zmq_sockets.h"
#include "common/wire/wire.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::EndlessSets;
using testing::LocalCluster;
using testing::RawPeer;
using testing::SmallRollout;
using testing::TempDir;
using testing::WaitFor;

TEST(DistFault, BadMessagesAreCountedAndDroppedWhileTrainingGoesOn) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.push_back("cluster.max_message_mb=1");
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 5; }, 20000));

  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Send(std::string("\xff\x01garbage that is no protobuf\x00\x13", 31)));
  {
    wire::Envelope wrong_version;
    wrong_version.mutable_heartbeat()->set_policy_version(1);
    wrong_version.set_protocol_version(static_cast<wire::ProtocolVersion>(99));
    ASSERT_TRUE(peer.Send(wrong_version.SerializeAsString()));
  }
  {
    wire::Envelope short_obs = SmallRollout();
    short_obs.mutable_rollout()->mutable_observations()->RemoveLast();
    ASSERT_TRUE(peer.Send(short_obs));
  }
  {
    wire::Envelope nan = SmallRollout();
    nan.mutable_rollout()->set_observations(7, std::nanf(""));
    ASSERT_TRUE(peer.Send(nan));
  }
  ASSERT_TRUE(peer.Send(std::string(1536 * 1024, 'x')));  // 1.5 MB, over the 1 MB limit
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().bad_messages() == 5; }, 10000))
      << "bad_messages " << cluster.Status().bad_messages();

  // A flood of oversized and garbage messages leaves the learner's memory bounded.
  const int64_t rss_before = ResidentKbOf(cluster.learner().pid());
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(peer.Send(std::string(1536 * 1024, 'y')));
    ASSERT_TRUE(peer.Send(std::string(100, static_cast<char>(i))));
  }
  // Beyond twice the limit the socket itself refuses the frame (and the connection).
  RawPeer huge(cluster.control());
  ASSERT_TRUE(huge.Send(std::string(3 << 20, 'z')));
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().bad_messages() >= 205; }, 20000))
      << "bad_messages " << cluster.Status().bad_messages();
  const int64_t rss_after = ResidentKbOf(cluster.learner().pid());
  EXPECT_LT(rss_after - rss_before, 64 * 1024) << "learner grew from " << rss_before << " kB";

  const auto before = cluster.Status();
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > before.iteration() + 5; }, 10000))
      << "training stopped after bad messages";
  EXPECT_TRUE(cluster.learner().running());
  EXPECT_EQ(cluster.Status().workers_alive(), 1u);
}

TEST(DistFault, KilledWorkerIsDroppedAndTrainingGoesOn) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.push_back("cluster.min_workers=2");
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  const size_t victim = cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 10; }, 20000));
  cluster.worker(victim).Signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 1; }, 5000));
  const double drop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_LT(drop_s, 3.0);
  const auto after = cluster.Status();
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > after.iteration() + 20; }, 10000))
      << "training stalled without the killed worker";
}

TEST(DistFault, StoppedWorkerIsDroppedThenRejoinsWhenContinued) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.push_back("cluster.min_workers=2");
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  const size_t frozen = cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 10; }, 20000));
  cluster.worker(frozen).Signal(SIGSTOP);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 1; }, 5000));
  const auto stopped = cluster.Status();
  ASSERT_TRUE(
      WaitFor([&] { return cluster.Status().iteration() > stopped.iteration() + 20; }, 10000))
      << "training stalled behind a stopped worker";
  cluster.worker(frozen).Signal(SIGCONT);
  // The learner dropped it; it is told so, says hello again and trains under its own record
  // (same host and pid: the same id, env offset and counts, live again).
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 2; }, 10000));
  const auto rejoined = cluster.Status();
  ASSERT_EQ(rejoined.workers_size(), 2);
  const int pid = cluster.worker(frozen).pid();
  int records = 0;
  for (const auto& w : rejoined.workers())
    records += w.pid() == pid && w.alive() && w.hellos() == 2;
  EXPECT_EQ(records, 1);
  EXPECT_TRUE(WaitFor(
      [&] {
        const auto now = cluster.Status();
        for (const auto& w : now.workers())
          if (w.pid() == pid && w.alive() && w.env_steps() > 0) return true;
        return false;
      },
      10000))
      << "the continued worker did not train again";
}

TEST(DistFault, LateWorkerJoinsAtTheNextVersion) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 20; }, 20000));
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor(
      [&] {
        const auto s = cluster.Status();
        return s.workers_size() == 2 && s.workers(1).env_steps() > 0;
      },
      15000));
  const auto s = cluster.Status();
  EXPECT_EQ(s.workers_alive(), 2u);
  EXPECT_EQ(s.bad_messages(), 0u);
}

TEST(DistFault, LearnerKilledAndResumedGetsItsWorkersBack) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.insert(sets.end(), {"cluster.min_workers=2", "train.checkpoint_every_iters=20"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 45; }, 20000));
  const std::string control = cluster.control();
  cluster.learner().Signal(SIGKILL);
  ASSERT_TRUE(cluster.learner().Wait(5000).has_value());

  // The new learner listens on the same control port, as a restarted service would.
  const std::string port = control.substr(control.rfind(':') + 1);
  sets.push_back("cluster.control_port=" + port);
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets, /*resume=*/true);
  ASSERT_EQ(cluster.control(), control);
  wire::StatusReport s;
  ASSERT_TRUE(WaitFor(
      [&] {
        s = cluster.Status();
        return s.workers_alive() == 2 && s.iteration() > 60;
      },
      20000))
      << "workers " << s.workers_alive() << " iteration " << s.iteration() << "\n"
      << cluster.LearnerLog();
  // Counters continued from the checkpoint (iteration 40 or later), not from zero.
  EXPECT_GE(s.env_steps(), 60 * 2 * 2 * 5);
  EXPECT_NE(cluster.LearnerLog().find("resumed from"), std::string::npos);
}

}  // namespace
}  // namespace dronerl
