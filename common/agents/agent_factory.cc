// MakeAgentFactory: the policy agent is probed once here, so a policy that does not fit the
// drone fails before FlyRoutes starts its threads.
#include "common/agents/agent_factory.h"

#include <stdexcept>

#include "common/agents/astar_agent.h"
#include "common/agents/policy_agent.h"

namespace dronerl {

AgentFactory MakeAgentFactory(const std::string& agent, const World& world,
                              const AStarOptions& astar,
                              const std::shared_ptr<const PolicySnapshot>& policy,
                              bool sample_actions) {
  if (agent == "astar") {
    const World* w = &world;
    return [w, astar] { return std::make_unique<AStarAgent>(*w, astar); };
  }
  if (agent != "policy")
    throw std::invalid_argument("unknown agent '" + agent + "' (policy or astar)");
  if (policy == nullptr) throw std::invalid_argument("the policy agent needs a policy");
  PolicyAgent probe(policy);  // refuses a policy that does not fit the drone
  return [policy, sample_actions] { return std::make_unique<PolicyAgent>(policy, sample_actions); };
}

}  // namespace dronerl
