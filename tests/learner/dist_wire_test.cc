// The wire codec, the rollout merge, the barrier and the membership table, in one process:
// every decode check rejects what it must and accepts what it must, merged rollouts equal
// one collector's, and the barrier's rules hold.
#include <gtest/gtest.h>

#include <cmath>

#include "common/app/config.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/rollout_collector.h"
#include "common/sim/env_factory.h"
#include "common/wire/wire.h"
#include "learner/rollout_barrier.h"
#include "learner/rollout_merge.h"
#include "learner/worker_registry.h"

namespace dronerl {
namespace {

Rollout SmallRollout(int envs = 2, int steps = 3, int obs = 4) {
  Rollout r;
  r.num_envs = envs;
  r.n_steps = steps;
  r.obs_size = obs;
  r.policy_version = 9;
  const int n = envs * steps;
  for (int i = 0; i < n * obs; ++i) r.obs.push_back(0.25f * i);
  for (int i = 0; i < n; ++i) {
    r.actions.push_back(i % 3);
    r.rewards.push_back(-0.5f * i);
    r.terminated.push_back(i == 1);
    r.truncated.push_back(i == 4);
  }
  r.last_obs.assign(envs * obs, 1.5f);
  r.truncated_index = {4};
  r.truncated_obs.assign(obs, 2.5f);
  r.episodes.push_back({Outcome::kGroundContact, -100.0, 7, 1.4, 3.2});
  return r;
}

Status Decode(const std::string& bytes, wire::Envelope* out, WireLimits limits = {}) {
  return DecodeEnvelope(bytes.data(), bytes.size(), limits, out);
}

std::string Encoded(const Rollout& r) {
  wire::Envelope envelope;
  RolloutToWire(r, envelope.mutable_rollout());
  return EncodeEnvelope(envelope);
}

TEST(DistWire, RolloutRoundTripsExactly) {
  const Rollout r = SmallRollout();
  wire::Envelope decoded;
  ASSERT_TRUE(Decode(Encoded(r), &decoded).ok());
  Rollout back;
  RolloutFromWire(decoded.rollout(), &back);
  EXPECT_EQ(back.obs, r.obs);
  EXPECT_EQ(back.actions, r.actions);
  EXPECT_EQ(back.rewards, r.rewards);
  EXPECT_EQ(back.terminated, r.terminated);
  EXPECT_EQ(back.truncated, r.truncated);
  EXPECT_EQ(back.last_obs, r.last_obs);
  EXPECT_EQ(back.truncated_index, r.truncated_index);
  EXPECT_EQ(back.truncated_obs, r.truncated_obs);
  EXPECT_EQ(back.policy_version, 9u);
  ASSERT_EQ(back.episodes.size(), 1u);
  EXPECT_EQ(back.episodes[0].outcome, Outcome::kGroundContact);
  EXPECT_EQ(back.episodes[0].steps, 7);
}

TEST(DistWire, RejectsGarbageVersionAndEmptyEnvelopes) {
  wire::Envelope out;
  EXPECT_FALSE(Decode("\xff\xff\xff\xff not protobuf", &out).ok());
  wire::Envelope heartbeat;
  heartbeat.mutable_heartbeat();
  heartbeat.set_protocol_version(static_cast<wire::ProtocolVersion>(1));  // before actor_only
  const Status version = Decode(heartbeat.SerializeAsString(), &out);
  EXPECT_NE(version.message().find("protocol version 1"), std::string::npos) << version.message();
  wire::Envelope empty;
  EXPECT_FALSE(Decode(EncodeEnvelope(empty), &out).ok());
  EXPECT_TRUE(Decode(EncodeEnvelope(heartbeat), &out).ok());  // Encode stamps the version
}

TEST(DistWire, RejectsOversizedMessages) {
  WireLimits limits;
  limits.max_message_bytes = 100;
  wire::Envelope out;
  const Status status = Decode(Encoded(SmallRollout(8, 8, 4)), &out, limits);
  EXPECT_NE(status.message().find("exceeds the limit"), std::string::npos) << status.message();
}

TEST(DistWire, RejectsEveryShapeMismatch) {
  using Mutation = void (*)(Rollout&);
  const std::vector<std::pair<const char*, Mutation>> cases = {
      {"obs", [](Rollout& r) { r.obs.pop_back(); }},
      {"actions", [](Rollout& r) { r.actions.push_back(0); }},
      {"rewards", [](Rollout& r) { r.rewards.pop_back(); }},
      {"terminated", [](Rollout& r) { r.terminated.pop_back(); }},
      {"truncated", [](Rollout& r) { r.truncated.push_back(0); }},
      {"last_obs", [](Rollout& r) { r.last_obs.pop_back(); }},
      {"truncated_obs", [](Rollout& r) { r.truncated_obs.push_back(0); }},
      {"flags must be 0 or 1", [](Rollout& r) { r.terminated[0] = 2; }},
      {"truncated_index", [](Rollout& r) { r.truncated_index[0] = 3; }},  // step 3 not truncated
      {"truncated_index", [](Rollout& r) { r.truncated_index[0] = 600; }},
      {"action space", [](Rollout& r) { r.actions[2] = -1; }},
      {"num_envs", [](Rollout& r) { r.num_envs = 0; }},
      {"non-finite", [](Rollout& r) { r.obs[5] = std::nanf(""); }},
      {"non-finite", [](Rollout& r) { r.rewards[0] = INFINITY; }},
      {"non-finite", [](Rollout& r) { r.truncated_obs[0] = -INFINITY; }},
      {"episode", [](Rollout& r) { r.episodes[0].outcome = Outcome::kRunning; }},
      {"episode", [](Rollout& r) { r.episodes[0].episode_return = NAN; }},
  };
  for (const auto& [needle, mutate] : cases) {
    Rollout r = SmallRollout();
    mutate(r);
    wire::Envelope out;
    const Status status = Decode(Encoded(r), &out);
    EXPECT_FALSE(status.ok()) << needle;
    EXPECT_NE(status.message().find(needle), std::string::npos)
        << needle << " not in: " << status.message();
  }
}

TEST(DistWire, ChecksTheShapeTheLearnerExpects) {
  wire::Rollout r;
  RolloutToWire(SmallRollout(), &r);
  EXPECT_TRUE(CheckRollout(r, {}, {2, 3, 4, 3}).ok());
  EXPECT_FALSE(CheckRollout(r, {}, {3, 3, 4, 3}).ok());  // envs
  EXPECT_FALSE(CheckRollout(r, {}, {2, 5, 4, 3}).ok());  // n_steps
  EXPECT_FALSE(CheckRollout(r, {}, {2, 3, 5, 3}).ok());  // obs size
  EXPECT_FALSE(CheckRollout(r, {}, {2, 3, 4, 2}).ok());  // action 2 out of [0, 2)
}

// The learner's one check happens in the decode, with the shape it expects of the sender; a
// refused rollout stays in the envelope so the caller can tell which body it was, while an
// envelope that never parsed comes back empty.
TEST(DistWire, DecodeChecksARolloutAgainstTheExpectedShape) {
  const std::string bytes = Encoded(SmallRollout());
  wire::Envelope out;
  EXPECT_TRUE(DecodeEnvelope(bytes.data(), bytes.size(), {}, {2, 3, 4, 3}, &out).ok());
  const Status envs = DecodeEnvelope(bytes.data(), bytes.size(), {}, {3, 3, 4, 3}, &out);
  EXPECT_NE(envs.message().find("rollout.num_envs 2, expected 3"), std::string::npos)
      << envs.message();
  EXPECT_TRUE(out.has_rollout());
  const Status steps = DecodeEnvelope(bytes.data(), bytes.size(), {}, {2, 5, 4, 3}, &out);
  EXPECT_NE(steps.message().find("rollout.n_steps 3, expected 5"), std::string::npos);
  const Status action = DecodeEnvelope(bytes.data(), bytes.size(), {}, {2, 3, 4, 2}, &out);
  EXPECT_NE(action.message().find("action space"), std::string::npos);
  EXPECT_FALSE(DecodeEnvelope(bytes.data(), bytes.size() - 3, {}, {2, 3, 4, 3}, &out).ok());
  EXPECT_FALSE(out.has_rollout());
  EXPECT_EQ(out.body_case(), wire::Envelope::BODY_NOT_SET);
}

// Two collectors of 2 envs (global envs 0-1 and 2-3), merged, equal one collector of 4 envs.
TEST(DistMerge, MergedWorkersEqualOneProcess) {
  const Config config = LoadConfig(std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml",
                                   {"env.cartpole.max_episode_steps=7"});
  auto envs = [&](int n) {
    std::vector<std::unique_ptr<Env>> v;
    v.reserve(n);
    for (int i = 0; i < n; ++i) v.push_back(MakeEnv(config.env));
    return v;
  };
  RolloutCollector whole(envs(4), 10, 5, 0);
  RolloutCollector left(envs(2), 10, 5, 0);
  RolloutCollector right(envs(2), 10, 5, 2);
  A2CLearner learner(config.network, config.a2c,
                     ShapeFor(config.network, whole.obs_size(), whole.action_count()), 3, 1000);
  size_t truncations = 0;
  for (int round = 0; round < 3; ++round) {
    Rollout expected, parts[2], merged;
    whole.Collect(learner.net(), learner.normalizer(), learner.version(), &expected);
    left.Collect(learner.net(), learner.normalizer(), learner.version(), &parts[0]);
    right.Collect(learner.net(), learner.normalizer(), learner.version(), &parts[1]);
    // As the learner receives them: in wire form, merged straight into the block.
    wire::Rollout sent[2];
    RolloutToWire(parts[0], &sent[0]);
    RolloutToWire(parts[1], &sent[1]);
    const wire::Rollout* received[] = {&sent[0], &sent[1]};
    MergeRollouts(received, &merged);
    truncations += expected.truncated_index.size();
    EXPECT_EQ(merged.obs, expected.obs);
    EXPECT_EQ(merged.actions, expected.actions);
    EXPECT_EQ(merged.rewards, expected.rewards);
    EXPECT_EQ(merged.terminated, expected.terminated);
    EXPECT_EQ(merged.truncated, expected.truncated);
    EXPECT_EQ(merged.truncated_index, expected.truncated_index);
    EXPECT_EQ(merged.truncated_obs, expected.truncated_obs);
    EXPECT_EQ(merged.last_obs, expected.last_obs);
    ASSERT_EQ(merged.episodes.size(), expected.episodes.size());
    for (size_t i = 0; i < merged.episodes.size(); ++i) {
      EXPECT_EQ(merged.episodes[i].outcome, expected.episodes[i].outcome);
      EXPECT_EQ(merged.episodes[i].episode_return, expected.episodes[i].episode_return);
      EXPECT_EQ(merged.episodes[i].steps, expected.episodes[i].steps);
    }
    EXPECT_EQ(merged.num_envs, 4);
    EXPECT_EQ(merged.policy_version, expected.policy_version);
    learner.Update(expected);
  }
  EXPECT_GT(truncations, 0u);  // the re-indexing of truncations was exercised
}

wire::Rollout OfVersion(uint64_t version) {
  wire::Rollout r;
  r.set_policy_version(version);
  return r;
}

TEST(DistBarrier, WaitsForMembersRefusesStaleAndKeepsEarlyRollouts) {
  RolloutBarrier barrier(3);
  using R = RolloutBarrier::OfferResult;
  EXPECT_EQ(barrier.Offer(1, OfVersion(3)), R::kAccepted);  // early, before it opens
  barrier.Open(3, {1, 2, 5}, 0);
  EXPECT_FALSE(barrier.complete());
  EXPECT_EQ(barrier.Offer(2, OfVersion(2)), R::kStale);
  EXPECT_EQ(barrier.Offer(2, OfVersion(4)), R::kUnexpected);
  EXPECT_EQ(barrier.Offer(1, OfVersion(3)), R::kUnexpected);  // a repeat
  EXPECT_EQ(barrier.Offer(5, OfVersion(3)), R::kAccepted);
  EXPECT_FALSE(barrier.complete());
  EXPECT_FALSE(barrier.TimedOut(999, 1000));
  EXPECT_TRUE(barrier.TimedOut(1000, 1000));
  barrier.Drop(2);  // died
  EXPECT_TRUE(barrier.complete());
  EXPECT_EQ(barrier.Offer(7, OfVersion(3)), R::kAccepted);  // a late joiner, not waited for
  Rollout block;
  EXPECT_EQ(barrier.TakeMerged(&block), 3u);
  EXPECT_EQ(block.policy_version, 3u);
  EXPECT_FALSE(barrier.is_open());
  barrier.Open(4, {1}, 0);
  EXPECT_EQ(barrier.received(), 0u);  // version 3's rollouts do not carry over
}

TEST(DistRegistry, JoinOrderGivesIdsAndOffsetsAndSilenceDrops) {
  WorkerRegistry registry;
  wire::Hello hello;
  hello.set_role(wire::ROLE_TRAIN);
  WorkerRecord& a = registry.Join("a", hello, 3, 0);
  WorkerRecord& b = registry.Join("b", hello, 5, 0);
  hello.set_role(wire::ROLE_EVAL);
  registry.Join("c", hello, 2, 0);
  EXPECT_EQ(a.id, 1u);
  EXPECT_EQ(b.id, 2u);
  EXPECT_EQ(a.env_offset, 0);
  EXPECT_EQ(b.env_offset, 3);
  EXPECT_TRUE(registry.LiveTrainerIds().empty());  // none has spoken since its welcome
  registry.FindLive("a")->ready = true;
  registry.FindLive("b")->ready = true;
  registry.FindLive("c")->ready = true;
  EXPECT_EQ(registry.LiveTrainerIds(), (std::vector<uint32_t>{1, 2}));
  registry.Heard(*registry.FindLive("a"), 900);
  EXPECT_EQ(registry.DropSilent(1000, 500, 60000), (std::vector<uint32_t>{2, 3}));
  EXPECT_EQ(registry.FindLive("b"), nullptr);
  EXPECT_EQ(registry.live_count(), 1);
  // b comes back: a new member, a new id and offset.
  WorkerRecord& again = registry.Join("b", hello, 5, 1000);
  EXPECT_EQ(again.id, 4u);
  EXPECT_EQ(again.env_offset, 10);
  EXPECT_EQ(registry.workers().size(), 4u);
}

}  // namespace
}  // namespace dronerl
