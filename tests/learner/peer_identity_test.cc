// A peer's identity is stable and joining costs nothing (issue 25, item 5): a repeated hello,
// on the same connection or a new one, keeps the record and its lag (by CURVE key, else by
// host and pid), too-frequent hellos are refused, and a peer waits in the barrier only once a
// rollout of its has been accepted.
#include <gtest/gtest.h>

#include "learner/barrier_lag.h"
#include "learner/worker_registry.h"

namespace dronerl {
namespace {

wire::Hello HelloFrom(const std::string& host, int pid, wire::Role role = wire::ROLE_TRAIN) {
  wire::Hello hello;
  hello.set_host(host);
  hello.set_pid(pid);
  hello.set_role(role);
  return hello;
}

TEST(PeerIdentity, AHelloOnANewConnectionKeepsTheRecordAndItsLag) {
  WorkerRegistry registry;
  WorkerRecord& first = registry.Join("conn-1", HelloFrom("h", 42), 2, 0);
  const uint32_t id = first.id;
  const int64_t offset = first.env_offset;
  first.ready = true;
  first.lagging = true;
  first.missed_barriers = 2;
  WorkerRecord& again = registry.Join("conn-2", HelloFrom("h", 42), 2, 4000);
  EXPECT_EQ(again.id, id) << "a new hello made a new record";
  EXPECT_EQ(again.env_offset, offset);
  EXPECT_TRUE(again.lagging);
  EXPECT_EQ(again.missed_barriers, 2u);
  EXPECT_EQ(again.routing_id, "conn-2");
  EXPECT_EQ(registry.FindLive("conn-1"), nullptr);
  EXPECT_EQ(registry.live_count(), 1);
  EXPECT_EQ(registry.workers().size(), 1u);
}

TEST(PeerIdentity, AHelloOnTheSameConnectionKeepsTheRecord) {
  WorkerRegistry registry;
  const uint32_t id = registry.Join("conn", HelloFrom("h", 7), 2, 0).id;
  registry.Find(id)->lagging = true;
  const WorkerRecord& again = registry.Join("conn", HelloFrom("h", 7), 2, 4000);
  EXPECT_EQ(again.id, id);
  EXPECT_TRUE(again.alive);
  EXPECT_TRUE(again.lagging);
  EXPECT_EQ(registry.workers().size(), 1u);
}

TEST(PeerIdentity, AnotherPidOrKeyIsAnotherPeerAndItsConnectionRetiresTheOld) {
  WorkerRegistry registry;
  const uint32_t a = registry.Join("conn", HelloFrom("h", 7), 2, 0).id;
  auto b = registry.Hello("conn", HelloFrom("h", 8), 2, "", 10, 0);
  ASSERT_NE(b.record, nullptr);
  EXPECT_NE(b.record->id, a);
  EXPECT_EQ(b.retired, std::vector<uint32_t>{a});
  EXPECT_FALSE(registry.Find(a)->alive);
  // With security on, the key is part of the identity: the same process with its key keeps
  // its record; another key cannot take it over; workers sharing a key stay apart.
  auto k1 = registry.Hello("c1", HelloFrom("x", 1), 2, "KEY-A", 20, 0);
  auto k2 = registry.Hello("c2", HelloFrom("x", 1), 2, "KEY-A", 30, 0);
  EXPECT_EQ(k1.record->id, k2.record->id);
  EXPECT_TRUE(k2.rejoined);
  auto other_key = registry.Hello("c3", HelloFrom("x", 1), 2, "KEY-B", 40, 0);
  EXPECT_NE(other_key.record->id, k1.record->id);
  auto shared_key = registry.Hello("c4", HelloFrom("x", 2), 2, "KEY-A", 50, 0);
  EXPECT_NE(shared_key.record->id, k1.record->id);
}

TEST(PeerIdentity, HellosSoonerThanTheMinimumIntervalAreRefused) {
  WorkerRegistry registry;
  ASSERT_NE(registry.Hello("c", HelloFrom("h", 9), 2, "", 0, 1000).record, nullptr);
  const auto soon = registry.Hello("c2", HelloFrom("h", 9), 2, "", 400, 1000);
  EXPECT_EQ(soon.record, nullptr);
  EXPECT_NE(soon.refusal.find("cluster.min_hello_interval_ms"), std::string::npos);
  EXPECT_NE(registry.FindLive("c"), nullptr) << "a refused hello changes nothing";
  EXPECT_NE(registry.Hello("c2", HelloFrom("h", 9), 2, "", 1000, 1000).record, nullptr);
}

TEST(PeerIdentity, APeerThatNeverDeliveredIsNotWaitedForOnceAnotherHas) {
  WorkerRegistry registry;
  WorkerRecord& real = registry.Join("real", HelloFrom("h", 1), 2, 0);
  real.ready = true;
  WorkerRecord& silent = registry.Join("silent", HelloFrom("h", 2), 2, 0);
  silent.ready = true;
  // The run's start: nobody has delivered, so the barrier waits for both.
  EXPECT_EQ(BarrierMembers(registry), (std::vector<uint32_t>{real.id, silent.id}));
  (void)NoteDelivered(real);
  EXPECT_EQ(BarrierMembers(registry), std::vector<uint32_t>{real.id});
  // A peer joining later is not waited for until a rollout of its is accepted.
  WorkerRecord& late = registry.Join("late", HelloFrom("h", 3), 2, 10);
  late.ready = true;
  EXPECT_EQ(BarrierMembers(registry), std::vector<uint32_t>{real.id});
  (void)NoteDelivered(late);
  EXPECT_EQ(BarrierMembers(registry), (std::vector<uint32_t>{real.id, late.id}));
}

}  // namespace
}  // namespace dronerl
