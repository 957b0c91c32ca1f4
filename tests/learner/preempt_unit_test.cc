// The learner's side of preempting stragglers, in one process: the decode admits a preempted
// worker's shorter rollout only when asked to, the merge interleaves parts of different lengths
// (common/rl/rollout.h's uneven layout), advantages over the merged block equal each part's own,
// the barrier counts its delivered members, and the spread window's quantiles.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "common/base/uniform_unit.h"
#include "common/rl/advantages.h"
#include "common/wire/wire.h"
#include "learner/rollout_barrier.h"
#include "learner/rollout_merge.h"
#include "learner/rollout_spread.h"

namespace dronerl {
namespace {

constexpr int kObs = 3;

// A part of `envs` envs x `steps` steps; every value tells its part, row and field apart, and
// some steps end episodes (terminated, or truncated with a final observation).
Rollout Part(int envs, int steps, float tag) {
  Rollout r;
  r.num_envs = envs;
  r.n_steps = steps;
  r.obs_size = kObs;
  r.policy_version = 4;
  const int n = envs * steps;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kObs; ++k) r.obs.push_back(tag + 0.01f * i + 0.001f * k);
    r.actions.push_back(i % 2);
    r.rewards.push_back(tag + 0.5f * i);
    r.terminated.push_back(i % 5 == 2);
    const bool cut = i % 4 == 3 && i % 5 != 2;
    r.truncated.push_back(cut);
    if (cut) {
      r.truncated_index.push_back(i);
      r.truncated_obs.insert(r.truncated_obs.end(), kObs, tag + 7.0f + i);
    }
  }
  for (int e = 0; e < envs; ++e) r.last_obs.insert(r.last_obs.end(), kObs, tag + 9.0f + e);
  r.episodes.push_back({Outcome::kSuccess, tag, 3, 0.3, 1.0});
  return r;
}

wire::Rollout Wire(const Rollout& r) {
  wire::Rollout w;
  RolloutToWire(r, &w);
  return w;
}

// Where each row of the merged block comes from: (part, t, e), by rollout.h's rule.
struct Source {
  int part, t, e;
};
std::vector<Source> Sources(const std::vector<Rollout>& parts) {
  std::vector<Source> rows;
  int longest = 0;
  for (const Rollout& p : parts) longest = std::max(longest, p.n_steps);
  for (int t = 0; t < longest; ++t)
    for (int k = 0; k < static_cast<int>(parts.size()); ++k)
      if (t < parts[k].n_steps)
        for (int e = 0; e < parts[k].num_envs; ++e) rows.push_back({k, t, e});
  return rows;
}

TEST(PreemptDecode, AShorterRolloutPassesOnlyWithinTheAdmittedRange) {
  wire::Rollout r = Wire(Part(2, 3, 0.0f));
  EXPECT_FALSE(CheckRollout(r, {}, {2, 5, kObs, 2, 0}).ok()) << "n_steps exactly, as before";
  EXPECT_TRUE(CheckRollout(r, {}, {2, 5, kObs, 2, 2}).ok());
  EXPECT_TRUE(CheckRollout(r, {}, {2, 3, kObs, 2, 3}).ok());
  EXPECT_FALSE(CheckRollout(r, {}, {2, 5, kObs, 2, 4}).ok()) << "fewer than the minimum";
  EXPECT_FALSE(CheckRollout(r, {}, {2, 2, kObs, 2, 1}).ok()) << "more than n_steps";
  // Every array still has to match the n_steps the rollout declares.
  r.set_n_steps(4);
  const Status s = CheckRollout(r, {}, {2, 5, kObs, 2, 2});
  EXPECT_NE(s.message().find("rollout.obs has"), std::string::npos) << s.message();
}

TEST(PreemptMerge, PartsOfDifferentLengthsInterleaveTimeMajor) {
  const std::vector<Rollout> parts = {Part(2, 5, 0.0f), Part(3, 2, 100.0f), Part(1, 5, 200.0f)};
  std::vector<wire::Rollout> sent;
  sent.reserve(parts.size());
  for (const Rollout& p : parts) sent.push_back(Wire(p));
  const wire::Rollout* received[] = {&sent[0], &sent[1], &sent[2]};
  Rollout merged;
  MergeRollouts(received, &merged);
  EXPECT_EQ(merged.num_envs, 6);
  EXPECT_EQ(merged.n_steps, 5);
  EXPECT_EQ(merged.steps_per_env, (std::vector<int32_t>{5, 5, 2, 2, 2, 5}));
  EXPECT_EQ(merged.rows(), 10 + 6 + 5);
  const std::vector<Source> sources = Sources(parts);
  ASSERT_EQ(merged.actions.size(), sources.size());
  ASSERT_EQ(merged.obs.size(), sources.size() * kObs);
  size_t cuts = 0;
  for (size_t row = 0; row < sources.size(); ++row) {
    const Source& s = sources[row];
    const Rollout& p = parts[s.part];
    const size_t i = static_cast<size_t>(s.t) * p.num_envs + s.e;
    EXPECT_EQ(merged.rewards[row], p.rewards[i]) << row;
    EXPECT_EQ(merged.actions[row], p.actions[i]) << row;
    EXPECT_EQ(merged.terminated[row], p.terminated[i]) << row;
    EXPECT_EQ(merged.truncated[row], p.truncated[i]) << row;
    for (int k = 0; k < kObs; ++k) EXPECT_EQ(merged.obs[row * kObs + k], p.obs[i * kObs + k]);
    if (p.truncated[i]) {  // re-indexed to its row, its final observation alongside
      ASSERT_LT(cuts, merged.truncated_index.size());
      EXPECT_EQ(merged.truncated_index[cuts], static_cast<int32_t>(row));
      const auto c =
          std::find(p.truncated_index.begin(), p.truncated_index.end(), static_cast<int32_t>(i)) -
          p.truncated_index.begin();
      EXPECT_EQ(merged.truncated_obs[cuts * kObs], p.truncated_obs[c * kObs])
          << "the cut's own final observation";
      ++cuts;
    }
  }
  EXPECT_EQ(cuts, merged.truncated_index.size());
  std::vector<float> last_obs;
  for (const Rollout& p : parts)
    last_obs.insert(last_obs.end(), p.last_obs.begin(), p.last_obs.end());
  EXPECT_EQ(merged.last_obs, last_obs);
  EXPECT_EQ(merged.episodes.size(), 3u);
  // Parts of one length keep the uniform layout.
  const wire::Rollout* same[] = {&sent[0], &sent[2]};
  MergeRollouts(same, &merged);
  EXPECT_TRUE(merged.steps_per_env.empty());
  EXPECT_EQ(merged.rows(), 15);
}

TEST(PreemptMerge, AdvantagesOfAnUnevenBlockEqualEachPartsOwn) {
  const std::vector<Rollout> parts = {Part(2, 6, 0.0f), Part(3, 2, 100.0f), Part(2, 4, 200.0f)};
  std::vector<wire::Rollout> sent;
  sent.reserve(parts.size());
  for (const Rollout& p : parts) sent.push_back(Wire(p));
  const wire::Rollout* received[] = {&sent[0], &sent[1], &sent[2]};
  Rollout merged;
  MergeRollouts(received, &merged);
  const std::vector<Source> sources = Sources(parts);
  std::mt19937_64 rng(3);
  auto random_values = [&](size_t n) {
    std::vector<float> v(n);
    for (float& x : v) x = static_cast<float>(UniformUnit(rng)) * 2 - 1;
    return v;
  };
  // Values by part (as the critic would give them), gathered into the merged block's order.
  std::vector<std::vector<float>> values, last, cut;
  std::vector<float> merged_values(sources.size()), merged_last, merged_cut;
  for (const Rollout& p : parts) {
    values.push_back(random_values(static_cast<size_t>(p.rows())));
    last.push_back(random_values(static_cast<size_t>(p.num_envs)));
    cut.push_back(random_values(p.truncated_index.size()));
    merged_last.insert(merged_last.end(), last.back().begin(), last.back().end());
  }
  for (size_t row = 0; row < sources.size(); ++row) {
    const Source& s = sources[row];
    merged_values[row] = values[s.part][s.t * parts[s.part].num_envs + s.e];
  }
  std::vector<size_t> next_cut(parts.size(), 0);
  for (const Source& s : sources) {
    const Rollout& p = parts[s.part];
    if (p.truncated[s.t * p.num_envs + s.e]) merged_cut.push_back(cut[s.part][next_cut[s.part]++]);
  }
  const size_t rows = sources.size();
  std::vector<float> advantages(rows), returns(rows);
  ComputeAdvantages(merged, merged_values, merged_last, merged_cut, 0.9, 0.8, advantages, returns);
  for (size_t k = 0; k < parts.size(); ++k) {
    const size_t n = static_cast<size_t>(parts[k].rows());
    std::vector<float> a(n), r(n);
    ComputeAdvantages(parts[k], values[k], last[k], cut[k], 0.9, 0.8, a, r);
    for (size_t row = 0; row < rows; ++row) {
      const Source& s = sources[row];
      if (s.part != static_cast<int>(k)) continue;
      const size_t i = static_cast<size_t>(s.t) * parts[k].num_envs + s.e;
      EXPECT_EQ(advantages[row], a[i]) << "part " << k << " t " << s.t << " e " << s.e;
      EXPECT_EQ(returns[row], r[i]);
    }
  }
}

wire::Rollout OfVersion(uint64_t version) {
  wire::Rollout r;
  r.set_policy_version(version);
  return r;
}

TEST(PreemptBarrier, CountsItsDeliveredMembersOnly) {
  RolloutBarrier barrier(2);
  barrier.Open(2, {1, 2, 3, 4}, 0);
  EXPECT_EQ(barrier.members(), 4u);
  EXPECT_EQ(barrier.DeliveredMembers(), 0u);
  ASSERT_EQ(barrier.Offer(2, OfVersion(2)), RolloutBarrier::OfferResult::kAccepted);
  ASSERT_EQ(barrier.Offer(9, OfVersion(2)), RolloutBarrier::OfferResult::kAccepted);  // joined late
  EXPECT_EQ(barrier.DeliveredMembers(), 1u);
  barrier.Drop(3);  // died: not a delivery
  EXPECT_EQ(barrier.DeliveredMembers(), 1u);
  EXPECT_EQ(barrier.pending(), (std::set<uint32_t>{1, 4}));
}

TEST(PreemptSpread, QuantilesOfTheLastThousandIterations) {
  RolloutSpread spread;
  EXPECT_EQ(spread.Quantile(0.5), 0.0);
  spread.OnAccepted(100);
  spread.OnIteration();  // one rollout: no spread
  EXPECT_EQ(spread.Quantile(0.99), 0.0);
  for (int i = 1; i <= 2000; ++i) {  // spreads 1..2000 us; the window keeps 1001..2000
    spread.OnAccepted(10000);
    spread.OnAccepted(10000 + i / 2);
    spread.OnAccepted(10000 + i);
    spread.OnIteration();
  }
  EXPECT_EQ(spread.Quantile(0.5), 1500.0);
  EXPECT_EQ(spread.Quantile(0.99), 1990.0);
  EXPECT_EQ(spread.Quantile(1.0), 2000.0);
}

}  // namespace
}  // namespace dronerl
