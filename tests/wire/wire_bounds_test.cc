// The pre-parse bounds of the wire protocol (common/wire/wire_bounds.h) on hand-made wire bytes:
// amplification attempts (millions of empty entries that protobuf would materialise), merged
// bodies, unknown fields, oversized small bodies, learner-only bodies and malformed data are
// refused before parsing, and real messages of every kind pass. Plus the observation bound
// (a2c.max_abs_observation) of CheckRollout.
#include "common/wire/wire_bounds.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "common/wire/wire.h"

namespace dronerl {
namespace {

// Wire-format helpers: a varint, a tag, a length-delimited field.
std::string Varint(uint64_t v) {
  std::string out;
  while (v >= 0x80) {
    out += static_cast<char>((v & 0x7f) | 0x80);
    v >>= 7;
  }
  out += static_cast<char>(v);
  return out;
}
std::string Tag(int field, int wire_type) {
  return Varint((static_cast<uint64_t>(field) << 3) | wire_type);
}
std::string Delimited(int field, const std::string& payload) {
  return Tag(field, 2) + Varint(payload.size()) + payload;
}
// An envelope of the current protocol version with `body` as field `body_field`.
std::string Envelope(int body_field, const std::string& body) {
  return Tag(1, 0) + Varint(wire::PROTOCOL_VERSION_CURRENT) + Delimited(body_field, body);
}
std::string Repeat(const std::string& piece, size_t times) {
  std::string out;
  out.reserve(piece.size() * times);
  for (size_t i = 0; i < times; ++i) out += piece;
  return out;
}

Status Bounds(const std::string& bytes, const WireLimits& limits = {}) {
  return CheckEnvelopeBounds(bytes.data(), bytes.size(), limits);
}

void ExpectRefused(const Status& status, const std::string& needle) {
  EXPECT_FALSE(status.ok()) << needle;
  EXPECT_NE(status.message().find(needle), std::string::npos)
      << needle << " not in: " << status.message();
}

TEST(WireBoundsTest, HelloWithMillionsOfEmptyCapabilitiesIsRefusedBeforeParsing) {
  // 2 bytes on the wire each, a 32-byte std::string each once parsed.
  const std::string hello =
      Envelope(wire::Envelope::kHelloFieldNumber,
               Tag(1, 2) + Varint(4) + "host" + Repeat(Delimited(5, ""), 40000));
  ExpectRefused(Bounds(hello), "body of");  // a hello is a small body
  WireLimits roomy;
  roomy.max_small_body_bytes = 1u << 20;
  ExpectRefused(Bounds(hello, roomy), "Hello.capabilities has more than 16 entries");
  wire::Envelope out;
  ExpectRefused(DecodeEnvelope(hello.data(), hello.size(), roomy, &out), "capabilities");
  // 16 are fine.
  const std::string ok =
      Envelope(wire::Envelope::kHelloFieldNumber, Repeat(Delimited(5, "policy"), 16));
  EXPECT_TRUE(DecodeEnvelope(ok.data(), ok.size(), roomy, &out).ok());
  EXPECT_EQ(out.hello().capabilities_size(), 16);
}

TEST(WireBoundsTest, RolloutWithMillionsOfEmptyEpisodesIsRefusedQuickly) {
  const std::string rollout =
      Envelope(wire::Envelope::kRolloutFieldNumber, Repeat(Delimited(13, ""), 3'000'000));
  WireLimits learner;  // the learner's own: n_steps 8, 12 observations
  learner.max_n_steps = 8;
  learner.max_obs_size = 12;
  const auto start = std::chrono::steady_clock::now();
  ExpectRefused(Bounds(rollout, learner), "Rollout.episodes has more than 32768 entries");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(50));
}

TEST(WireBoundsTest, PackedVarintsAreCountedByElement) {
  // 1 byte per route id on the wire, 4 bytes each once parsed.
  const std::string job =
      Envelope(wire::Envelope::kEvalJobFieldNumber,
               Delimited(1, "astar") + Delimited(3, std::string(100001, '\x01')));
  ExpectRefused(Bounds(job), "EvalJob.route_ids has more than 100000 entries");
  const std::string fine =
      Envelope(wire::Envelope::kEvalJobFieldNumber,
               Delimited(1, "astar") + Delimited(3, Varint(300) + Varint(5) + Varint(70000)));
  wire::Envelope out;
  ASSERT_TRUE(DecodeEnvelope(fine.data(), fine.size(), {}, &out).ok());
  EXPECT_EQ(out.eval_job().route_ids_size(), 3);
  // A packed run whose last varint is cut is malformed.
  ExpectRefused(Bounds(Envelope(wire::Envelope::kEvalJobFieldNumber, Delimited(3, "\x81"))),
                "malformed packed");
}

TEST(WireBoundsTest, EmptyTaskResultsAndUnknownFieldsAreBounded) {
  const std::string results =
      Envelope(wire::Envelope::kTaskResultFieldNumber, Repeat(Delimited(3, ""), 100001));
  ExpectRefused(Bounds(results), "TaskResult.results has more than 100000 entries");
  // Unknown fields are kept by protobuf (an UnknownField each): a few pass, many do not.
  const std::string few =
      Envelope(wire::Envelope::kHeartbeatFieldNumber, Repeat(Tag(99, 0) + Varint(1), 3));
  EXPECT_TRUE(Bounds(few).ok()) << Bounds(few).message();
  const std::string many =
      Envelope(wire::Envelope::kHeartbeatFieldNumber, Repeat(Tag(99, 0) + Varint(1), 17));
  ExpectRefused(Bounds(many), "Heartbeat has more than 16 unknown fields");
  // A known field with the wrong wire type is an unknown field to protobuf, too.
  const std::string wrong =
      Envelope(wire::Envelope::kHelloFieldNumber, Repeat(Tag(5, 0) + Varint(1), 17));
  ExpectRefused(Bounds(wrong), "Hello has more than 16 unknown fields");
  ExpectRefused(Bounds(Repeat(Tag(77, 0) + Varint(1), 17)), "Envelope has more than 16 unknown");
}

TEST(WireBoundsTest, RepeatedSingularBodiesMergeAndAreCountedTogether) {
  // protobuf merges two hello bodies: 10 + 10 capabilities become 20.
  const std::string ten = Repeat(Delimited(5, "x"), 10);
  const std::string two = Envelope(wire::Envelope::kHelloFieldNumber, ten) +
                          Delimited(wire::Envelope::kHelloFieldNumber, ten);
  ExpectRefused(Bounds(two), "Hello.capabilities has more than 16");
}

TEST(WireBoundsTest, StringsAndSmallBodiesHaveSizeLimits) {
  const std::string big_host =
      Envelope(wire::Envelope::kHelloFieldNumber, Delimited(1, std::string(70000, 'h')));
  ExpectRefused(Bounds(big_host), "a hello body of");
  WireLimits tight;
  tight.max_string_bytes = 100;
  ExpectRefused(
      Bounds(Envelope(wire::Envelope::kEvalJobFieldNumber, Delimited(2, std::string(101, 'e'))),
             tight),
      "EvalJob.route_set is longer than 100 bytes");
}

TEST(WireBoundsTest, TheLearnerRefusesBodiesOnlyALearnerSends) {
  wire::Envelope task;
  task.mutable_task()->set_agent("astar");
  task.mutable_task()->add_route_ids(3);
  const std::string bytes = EncodeEnvelope(task);
  EXPECT_TRUE(Bounds(bytes).ok());
  WireLimits learner;
  learner.allow_learner_bodies = false;
  ExpectRefused(Bounds(bytes, learner), "a task body is never sent to this side");
}

TEST(WireBoundsTest, MalformedDataIsRefused) {
  ExpectRefused(Bounds(std::string("\x0a\x05\x01", 3)), "truncated");  // body longer than data
  ExpectRefused(Bounds(Tag(3, 3)), "groups");
  ExpectRefused(Bounds(std::string("\x08\x02\x00\x08\x02", 5)), "malformed wire data");  // tag 0
  EXPECT_TRUE(Bounds("").ok());  // empty: DecodeEnvelope then says "without a body"
}

TEST(WireBoundsTest, RealMessagesPass) {
  Rollout r;
  r.num_envs = 2;
  r.n_steps = 3;
  r.obs_size = 4;
  r.obs.assign(24, 1.0f);
  r.actions.assign(6, 1);
  r.rewards.assign(6, 0.5f);
  r.terminated.assign(6, 0);
  r.truncated.assign(6, 0);
  r.last_obs.assign(8, 2.0f);
  r.episodes.push_back({Outcome::kSuccess, 10.0, 3, 0.3, 2.0});
  wire::Envelope rollout;
  RolloutToWire(r, rollout.mutable_rollout());
  const std::string bytes = EncodeEnvelope(rollout);
  WireLimits learner;
  learner.max_n_steps = 3;
  learner.max_obs_size = 4;
  learner.allow_learner_bodies = false;
  wire::Envelope out;
  EXPECT_TRUE(DecodeEnvelope(bytes.data(), bytes.size(), learner, &out).ok());
  learner.max_obs_size = 3;  // 24 observations, more than 2 envs x 3 steps x 3
  learner.max_envs = 2;
  ExpectRefused(DecodeEnvelope(bytes.data(), bytes.size(), learner, &out),
                "Rollout.observations has more than 18 entries");

  wire::Envelope welcome;
  auto* w = welcome.mutable_welcome();
  w->set_envs(4);
  w->set_heartbeat_interval_ms(100);
  w->set_heartbeat_liveness(3);
  w->set_config_yaml(std::string(5000, 'c'));
  auto* policy = w->mutable_weights()->mutable_policy();
  policy->mutable_architecture()->add_hidden(64);
  policy->mutable_architecture()->add_hidden(64);
  for (int i = 0; i < 10000; ++i) policy->add_params(0.5f);
  for (int i = 0; i < 12; ++i) policy->mutable_normalizer()->add_mean(0.0);
  const std::string welcome_bytes = EncodeEnvelope(welcome);
  EXPECT_TRUE(DecodeEnvelope(welcome_bytes.data(), welcome_bytes.size(), {}, &out).ok());
  WireLimits few_params;
  few_params.max_policy_params = 9999;
  ExpectRefused(Bounds(welcome_bytes, few_params), "PolicyWeights.params has more than 9999");
}

TEST(WireBoundsTest, ObservationsBeyondTheBoundAreBadMessages) {
  Rollout r;
  r.num_envs = 1;
  r.n_steps = 1;
  r.obs_size = 2;
  r.obs = {1.0f, 9000.0f};
  r.actions = {0};
  r.rewards = {0.0f};
  r.terminated = {0};
  r.truncated = {0};
  r.last_obs = {0.0f, 0.0f};
  wire::Rollout w;
  RolloutToWire(r, &w);
  WireLimits limits;
  limits.max_abs_observation = 1e4;
  EXPECT_TRUE(CheckRollout(w, limits).ok());
  w.set_observations(1, -2e4f);
  ExpectRefused(CheckRollout(w, limits), "observation beyond");
  w.set_observations(1, 0.0f);
  w.set_last_obs(0, 1e30f);  // finite, but it would poison the normaliser
  ExpectRefused(CheckRollout(w, limits), "a2c.max_abs_observation");
}

// a2c.max_abs_reward: a reward beyond it, or an episode's return beyond it times the episode's
// steps, is a bad message; so is a collect_seconds beyond an hour (it is shown in the status).
TEST(WireBoundsTest, RewardsReturnsAndCollectSecondsBeyondTheirBoundsAreBadMessages) {
  Rollout r;
  r.num_envs = 1;
  r.n_steps = 2;
  r.obs_size = 1;
  r.obs = {0.0f, 0.0f};
  r.actions = {0, 0};
  r.rewards = {-9000.0f, 100.0f};
  r.terminated = {0, 1};
  r.truncated = {0, 0};
  r.last_obs = {0.0f};
  EpisodeSummary episode;
  episode.outcome = Outcome::kSuccess;
  episode.steps = 2;
  episode.episode_return = 19000.0;
  r.episodes.push_back(episode);
  wire::Rollout w;
  RolloutToWire(r, &w);
  WireLimits limits;
  limits.max_abs_reward = 1e4;
  EXPECT_TRUE(CheckRollout(w, limits).ok());
  w.set_rewards(0, 1e30f);  // finite, but it would wreck the critic
  ExpectRefused(CheckRollout(w, limits), "a2c.max_abs_reward");
  w.set_rewards(0, 0.0f);
  w.mutable_episodes(0)->set_episode_return(1e300);
  ExpectRefused(CheckRollout(w, limits), "return");
  w.mutable_episodes(0)->set_episode_return(-20001.0);  // 2 steps: +-2e4 at most
  ExpectRefused(CheckRollout(w, limits), "return");
  w.mutable_episodes(0)->set_episode_return(0.0);
  w.set_collect_seconds(1e300);
  ExpectRefused(CheckRollout(w, limits), "collect_seconds");
  w.set_collect_seconds(3.5);
  EXPECT_TRUE(CheckRollout(w, limits).ok());
}

}  // namespace
}  // namespace dronerl
