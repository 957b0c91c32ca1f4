// Barrier membership: a worker that misses cluster.max_missed_barriers barriers in a row
// leaves the barrier, stays live, and re-enters with its next accepted rollout; when every
// live trainer lags, the barrier waits for all of them rather than for nobody.
#include "learner/barrier_lag.h"

#include <gtest/gtest.h>

#include "learner/rollout_barrier.h"

namespace dronerl {
namespace {

WorkerRegistry TwoTrainers() {
  WorkerRegistry registry;
  wire::Hello hello;
  hello.set_role(wire::ROLE_TRAIN);
  // Both have delivered before (members of the barrier): these tests are about lag.
  for (const char* name : {"real", "silent"}) {  // ids 1 and 2
    WorkerRecord& w = registry.Join(name, hello, 2, 0);
    w.ready = true;
    w.delivered = true;
  }
  return registry;
}

wire::Rollout OfVersion(uint64_t version) {
  wire::Rollout r;
  r.set_policy_version(version);
  return r;
}

TEST(BarrierLag, AWorkerThatMissesTwoBarriersIsNoLongerWaitedFor) {
  WorkerRegistry registry = TwoTrainers();
  RolloutBarrier barrier(0);
  for (uint64_t v = 0; v < 2; ++v) {
    EXPECT_EQ(BarrierMembers(registry), (std::vector<uint32_t>{1, 2}));
    barrier.Open(v, BarrierMembers(registry), 0);
    ASSERT_EQ(barrier.Offer(1, OfVersion(v)), RolloutBarrier::OfferResult::kAccepted);
    EXPECT_FALSE(barrier.complete());  // waits for the silent one until the time-out
    const auto started = NoteMissedBarrier(registry, barrier.pending(), 2);
    EXPECT_EQ(started, v == 1 ? std::vector<uint32_t>{2} : std::vector<uint32_t>{});
    Rollout block;
    (void)barrier.TakeMerged(&block);
  }
  const WorkerRecord& silent = *registry.Find(2);
  EXPECT_TRUE(silent.lagging);
  EXPECT_TRUE(silent.alive);
  EXPECT_EQ(silent.missed_barriers, 2u);
  EXPECT_EQ(BarrierMembers(registry), (std::vector<uint32_t>{1}));
  barrier.Open(2, BarrierMembers(registry), 0);
  ASSERT_EQ(barrier.Offer(1, OfVersion(2)), RolloutBarrier::OfferResult::kAccepted);
  EXPECT_TRUE(barrier.complete()) << "the real worker alone completes the barrier";
}

TEST(BarrierLag, AnAcceptedRolloutBringsItBack) {
  WorkerRegistry registry = TwoTrainers();
  NoteMissedBarrier(registry, {2}, 2);
  EXPECT_FALSE(registry.Find(2)->lagging);  // one miss is forgiven
  NoteMissedBarrier(registry, {2}, 2);
  ASSERT_TRUE(registry.Find(2)->lagging);
  EXPECT_TRUE(NoteDelivered(*registry.Find(2)));
  EXPECT_FALSE(registry.Find(2)->lagging);
  EXPECT_EQ(registry.Find(2)->missed_barriers, 0u);
  EXPECT_EQ(registry.Find(2)->barriers_missed_total, 2u);
  EXPECT_EQ(BarrierMembers(registry), (std::vector<uint32_t>{1, 2}));
  EXPECT_FALSE(NoteDelivered(*registry.Find(1)));
}

TEST(BarrierLag, WhenEveryTrainerLagsTheBarrierWaitsForAll) {
  WorkerRegistry registry = TwoTrainers();
  for (int i = 0; i < 3; ++i) NoteMissedBarrier(registry, {1, 2}, 2);
  EXPECT_TRUE(registry.Find(1)->lagging);
  EXPECT_EQ(BarrierMembers(registry), (std::vector<uint32_t>{1, 2}));
}

}  // namespace
}  // namespace dronerl
