// PolicyAgent::Act: a finite observation gets an action; a NaN or an infinity anywhere gets
// InvalidArgument and no action, where the arithmetic alone gives action 0 without a sign.
#include "common/agents/policy_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/nn/finite_observation.h"

namespace dronerl {
namespace {

std::shared_ptr<const PolicySnapshot> DronePolicy() {
  NetworkShape shape;
  shape.obs_size = kDroneObservationSize;
  shape.action_count = kDroneActionCount;
  auto policy = std::make_shared<PolicySnapshot>();
  policy->net = ActorCritic(shape);
  policy->norm = RunningNorm(shape.obs_size, true, 10.0);
  return policy;
}

TEST(PolicyAgentTest, ANonFiniteObservationIsAnErrorNotAnAction) {
  const auto policy = DronePolicy();
  PolicyAgent agent(policy);
  std::mt19937_64 rng(1);
  std::vector<float> obs(kDroneObservationSize, 0.25f);
  int action = -1;
  ASSERT_TRUE(agent.Act(obs, rng, &action).ok());
  EXPECT_GE(action, 0);
  EXPECT_LT(action, kDroneActionCount);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    std::vector<float> broken = obs;
    broken[7] = bad;
    action = -1;
    const Status s = agent.Act(broken, rng, &action);
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << bad;
    EXPECT_NE(s.message().find("row 0, float 7 is"), std::string::npos) << s.message();
    EXPECT_EQ(action, -1) << "no action is chosen for a bad observation";
  }
  // What the check prevents: the normaliser and the actor alone turn a NaN into action 0.
  std::vector<float> nan_obs(kDroneObservationSize, std::numeric_limits<float>::quiet_NaN());
  std::vector<float> normalised(nan_obs.size());
  policy->norm.Normalize(nan_obs, normalised);
  MatrixRM logits;
  policy->net.Logits(Eigen::Map<const MatrixRM>(normalised.data(), 1, kDroneObservationSize),
                     &logits);
  EXPECT_EQ(GreedyAction({logits.data(), static_cast<size_t>(logits.cols())}), 0);
}

TEST(PolicyAgentTest, AnObservationOfTheWrongSizeIsAnError) {
  PolicyAgent agent(DronePolicy());
  std::mt19937_64 rng(1);
  std::vector<float> obs(kDroneObservationSize - 1, 0.0f);
  int action = -1;
  EXPECT_EQ(agent.Act(obs, rng, &action).code(), Status::Code::kInvalidArgument);
}

TEST(FiniteObservationTest, NamesTheFirstBadFloatsRowAndIndex) {
  std::vector<float> rows(12, 1.0f);
  EXPECT_TRUE(CheckFiniteObservations(rows, 4).ok());
  rows[9] = -std::numeric_limits<float>::infinity();
  rows[10] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(CheckFiniteObservations(rows, 4).message().find("row 2, float 1 is -inf"),
            std::string::npos)
      << CheckFiniteObservations(rows, 4).message();
}

}  // namespace
}  // namespace dronerl
