// RunTask: the same FlyRoutes and agents as `dronerl eval --local`, so pool and local
// evaluation fly identical routes (the noise seed is the route's, not the worker's).
#include "worker/task_runner.h"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <vector>

#include "common/agents/agent_factory.h"
#include "common/agents/route_eval.h"
#include "common/base/idle_priority.h"
#include "common/rl/policy_weights.h"
#include "common/sim/env_factory.h"
#include "common/wire/eval_wire.h"

namespace dronerl {

namespace {

// The task's weights for the policy agent; none for A*, which flies without.
std::shared_ptr<const PolicySnapshot> TaskPolicy(const wire::Task& task) {
  if (task.agent() != "policy") return nullptr;
  auto policy = std::make_shared<PolicySnapshot>();
  if (const Status s = FromProto(task.weights().policy(), policy.get()); !s.ok())
    throw std::invalid_argument("the task's weights: " + s.message());
  policy->version = task.weights().version();
  return policy;
}

}  // namespace

wire::TaskResult RunTask(const wire::Task& task, const std::shared_ptr<const World>& world,
                         const Config& config, int threads) {
  wire::TaskResult out;
  out.set_job_id(task.job_id());
  out.set_task_id(task.task_id());
  try {
    const AgentFactory factory = MakeAgentFactory(task.agent(), *world, config.eval.astar,
                                                  TaskPolicy(task), task.sample_actions());
    const std::vector<int> ids(task.route_ids().begin(), task.route_ids().end());
    const std::string set = task.route_set().empty() ? "eval" : task.route_set();
    for (const RouteResult& r : FlyRoutes(world, set, ids, threads, factory))
      RouteResultToWire(r, out.add_results());
  } catch (const std::exception& e) {
    out.clear_results();
    out.set_error(e.what());
  }
  return out;
}

TaskRunner::TaskRunner(Config config, int threads)
    : config_(std::move(config)), threads_(threads) {}

TaskRunner::~TaskRunner() {
  if (thread_.joinable()) thread_.join();
}

bool TaskRunner::Start(const wire::Task& task) {
  if (busy_.load()) return false;
  if (thread_.joinable()) thread_.join();
  busy_ = true;
  thread_ = std::thread([this, task] {
    // The learner's check beside training: only the time the collector leaves idle.
    if (task.background() && !RunThisThreadAtIdlePriority())
      spdlog::debug("task {}: idle priority refused, flying at normal priority", task.task_id());
    wire::TaskResult result;
    try {
      EnvOptions env = config_.env;
      if (task.has_town_seed()) env.town.seed = task.town_seed();
      result = RunTask(task, SharedWorld(env), config_, threads_);
    } catch (const std::exception& e) {  // the world could not be built
      result.set_job_id(task.job_id());
      result.set_task_id(task.task_id());
      result.set_error(e.what());
    }
    if (!result.error().empty())
      spdlog::warn("evaluation task {} of job {} failed: {}", task.task_id(), task.job_id(),
                   result.error());
    std::lock_guard<std::mutex> lock(mutex_);
    result_ = std::move(result);
    busy_ = false;
  });
  return true;
}

std::optional<wire::TaskResult> TaskRunner::TakeResult() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<wire::TaskResult> out;
  out.swap(result_);
  return out;
}

}  // namespace dronerl
