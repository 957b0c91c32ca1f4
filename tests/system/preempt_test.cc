// Preempting stragglers (cluster.sync_fraction), with real processes on loopback: beside a
// fast peer written from the wire protocol, a real worker made slow by env.sim_latency_ms is
// preempted once half the barrier has delivered, sends shorter rollouts, and the learner
// trains on fewer rows than a full batch; at sync_fraction 1.0 nobody is ever preempted and
// every batch is full; a Preempt (or an oversized one) sent to the learner is a bad message.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <thread>

#include "bench/wire_peers.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::EndlessSets;
using testing::LocalCluster;
using testing::RawPeer;
using testing::TempDir;
using testing::WaitFor;

constexpr int kSteps = 8;      // a2c.n_steps; a preempted rollout holds 2 to 8 of them
constexpr int kFullRows = 32;  // two members of 2 envs x 8 steps
constexpr int kObsSize = 12;   // the drone's observation (smoke.yaml)

// A learner of 8-step rollouts, a real worker of 2 envs waiting 40 ms per decision step (a
// full rollout takes 320 ms), and a peer of 2 envs that delivers as soon as it hears of a new
// version (within a heartbeat, 100 ms). Runs `check` on the cluster while the peer delivers.
void WithASlowWorkerAndAFastPeer(const std::string& sync_fraction,
                                 const std::function<void(LocalCluster&)>& check) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.insert(sets.end(), {"a2c.n_steps=" + std::to_string(kSteps), "env.sim_latency_ms=40",
                           "cluster.barrier_timeout_ms=5000", "eval.every_iters=0",
                           "cluster.sync_fraction=" + sync_fraction});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 0; }, 30000))
      << cluster.LearnerLog();
  WirePeer fast(cluster.control(), PeerMode::kSilent, 2, kSteps, kObsSize);
  std::atomic<bool> done{false};
  std::thread deliver([&] {
    while (!done.load()) {  // a repeat for a version already delivered is merely dropped
      fast.DeliverRollout();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  check(cluster);
  done = true;
  deliver.join();
}

const wire::WorkerStatus* RealWorker(const wire::StatusReport& s) {
  for (const auto& w : s.workers())
    if (w.alive() && w.host() != "wire-peer") return &w;
  return nullptr;
}

TEST(Preempt, HalfTheBarrierDeliveredPreemptsTheSlowWorkerAndTrainsOnFewerRows) {
  WithASlowWorkerAndAFastPeer("0.5", [](LocalCluster& cluster) {
    ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 2; }, 10000));
    const uint32_t start = cluster.Status().iteration();
    // Both members in every barrier now; the rate window (about a second) fills in.
    ASSERT_TRUE(WaitFor(
        [&] {
          const auto s = cluster.Status();
          const auto* real = RealWorker(s);
          return s.iteration() > start + 10 && s.stragglers_preempted() > 5 && real &&
                 real->preempted() > 5 && s.rows_per_iteration() > 0;
        },
        30000))
        << cluster.LearnerLog();
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a window of both members
    const auto s = cluster.Status();
    EXPECT_LT(s.rows_per_iteration(), kFullRows) << "preempted rollouts are shorter";
    EXPECT_GE(s.rows_per_iteration(), 16 + 2 * 2) << "at least min_rollout_fraction of them";
    EXPECT_EQ(s.bad_messages(), 0u) << "short rollouts are accepted, not refused";
    EXPECT_EQ(s.state(), "training");
    EXPECT_GT(s.rollout_spread_us_p99(), 0.0);
    EXPECT_GE(s.rollout_spread_us_p99(), s.rollout_spread_us_p50());
    // Only the slow one is preempted: the peer is always first.
    for (const auto& w : s.workers())
      if (w.host() == "wire-peer") EXPECT_LT(w.preempted(), s.stragglers_preempted() / 2);
  });
}

TEST(Preempt, AtSyncFractionOneNobodyIsPreemptedAndEveryBatchIsFull) {
  WithASlowWorkerAndAFastPeer("1.0", [](LocalCluster& cluster) {
    ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 2; }, 10000));
    const uint32_t start = cluster.Status().iteration();
    ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > start + 6; }, 30000))
        << cluster.LearnerLog();
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a window of both members
    const auto s = cluster.Status();
    EXPECT_EQ(s.stragglers_preempted(), 0.0);
    for (const auto& w : s.workers()) EXPECT_EQ(w.preempted(), 0u) << w.host();
    EXPECT_EQ(s.rows_per_iteration(), kFullRows);
    EXPECT_GT(s.rollout_spread_us_p50(), 0.0) << "computed at 1.0 too: the slow one is last";
  });
}

TEST(Preempt, APreemptSentToTheLearnerIsABadMessageAndTrainingGoesOn) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.insert(sets.end(), {"cluster.sync_fraction=0.5", "eval.every_iters=0"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 2; }, 30000))
      << cluster.LearnerLog();
  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Hello(2, wire::ROLE_EVAL));  // known, but never a barrier member
  const uint32_t bad = cluster.Status().bad_messages();
  wire::Envelope preempt;
  preempt.mutable_preempt()->set_policy_version(1);
  ASSERT_TRUE(peer.Send(preempt));
  // An oversized one: protocol version 2, then body 13 (preempt) of 100 kB.
  std::string oversized = {'\x08', '\x02', '\x6a', '\xa0', '\x8d', '\x06'};  // length 100000
  oversized.append(100000, '\x01');
  ASSERT_TRUE(peer.Send(oversized));
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().bad_messages() >= bad + 2; }, 5000))
      << cluster.LearnerLog();
  const uint32_t iteration = cluster.Status().iteration();
  EXPECT_TRUE(WaitFor([&] { return cluster.Status().iteration() > iteration + 5; }, 10000));
  EXPECT_TRUE(cluster.learner().running());
  EXPECT_NE(cluster.LearnerLog().find("preempt body is never sent to this side"), std::string::npos)
      << cluster.LearnerLog();
}

}  // namespace
}  // namespace dronerl
