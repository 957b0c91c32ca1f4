// Periodic greedy evaluation during drone training (eval.every_iters): the current policy
// flies the first eval.routes_during_training TRAINING routes (never the evaluation set, so
// choosing the best checkpoint does not peek at the test routes) -> greedy_eval.csv and the
// run's best.pb checkpoint. With training towns (env.town.train_seeds) the routes are
// spread over the first kValidationTowns of them; otherwise the env's own town (kept by
// TrainingSession).
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "common/agents/eval_report.h"
#include "common/app/config.h"
#include "common/nn/actor_critic.h"
#include "common/nn/running_norm.h"
#include "common/sim/world.h"

namespace dronerl {

inline constexpr int kValidationTowns = 10;

class GreedyValidation {
 public:
  // Disabled (enabled() false) unless env.kind is drone and eval.every_iters > 0.
  // `csv_path` gets a header on creation and one row per Run.
  GreedyValidation(const Config& config, const std::filesystem::path& csv_path);

  bool enabled() const { return world_ != nullptr; }
  bool due(int64_t iteration) const { return enabled() && iteration % every_iters_ == 0; }

  // Flies the routes (eval.threads threads) and appends a row. Returns the report.
  EvalReport Run(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
                 int64_t env_steps, double wall_s);

 private:
  std::shared_ptr<const World> world_;  // the env's own town
  // The towns flown: world_, or with training towns the first few of them (the routes split
  // evenly), so best.pb is chosen on the towns training sees.
  std::vector<std::shared_ptr<const World>> towns_;
  int every_iters_ = 0;
  int routes_ = 0;
  int threads_ = 0;
  bool sample_actions_ = false;                                       // eval.sample_actions
  std::unique_ptr<FILE, int (*)(FILE*)> csv_{nullptr, &std::fclose};  // greedy_eval.csv
};

}  // namespace dronerl
