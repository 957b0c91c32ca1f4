// GreedyValidation: FlyRoutes with the PolicyAgent on training routes.
#include "learner/greedy_validation.h"

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"
#include "common/sim/env_factory.h"

namespace dronerl {

GreedyValidation::GreedyValidation(const Config& config, const std::filesystem::path& csv_path) {
  if (config.env.kind != "drone" || config.eval.every_iters <= 0) return;
  world_ = SharedWorld(config.env);
  every_iters_ = config.eval.every_iters;
  routes_ = std::min<int>(config.eval.routes_during_training,
                          static_cast<int>(world_->train_routes().size()));
  threads_ = config.eval.threads;
  sample_actions_ = config.eval.sample_actions;
  if (const auto towns = SharedTrainingTowns(config.env)) {
    for (int i = 0; i < std::min(towns->size(), kValidationTowns); ++i)
      towns_.push_back(towns->Get(i));
  } else {
    towns_.push_back(world_);
  }
  // O_NOFOLLOW: a link planted in the run directory would have rows appended elsewhere.
  const int fd =
      ::open(csv_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0 && errno == ELOOP)
    throw std::runtime_error("refusing to open " + csv_path.string() +
                             ": it is a symbolic link (not followed; remove it)");
  if (fd < 0)
    throw std::runtime_error("cannot open " + csv_path.string() + ": " + std::strerror(errno));
  struct stat st {};
  const bool fresh = ::fstat(fd, &st) == 0 && st.st_size == 0;
  csv_.reset(::fdopen(fd, "a"));
  if (fresh && csv_)
    std::fputs(
        "env_steps,wall_s,version,reached_pct,crash_obstacle_pct,crash_floor_pct,failed_pct\n",
        csv_.get());
}

EvalReport GreedyValidation::Run(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
                                 int64_t env_steps, double wall_s) {
  auto policy = std::make_shared<const PolicySnapshot>(PolicySnapshot{net, norm, version});
  const auto start = std::chrono::steady_clock::now();
  std::vector<RouteResult> results;
  const int per_town =
      (routes_ + static_cast<int>(towns_.size()) - 1) / static_cast<int>(towns_.size());
  for (size_t t = 0; t < towns_.size() && static_cast<int>(results.size()) < routes_; ++t) {
    const int count = std::min({per_town, routes_ - static_cast<int>(results.size()),
                                static_cast<int>(towns_[t]->train_routes().size())});
    std::vector<int> ids(count);
    std::iota(ids.begin(), ids.end(), 0);
    const auto flown = FlyRoutes(towns_[t], "train", ids, threads_, [&] {
      return std::make_unique<PolicyAgent>(policy, sample_actions_);
    });
    results.insert(results.end(), flown.begin(), flown.end());
  }
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EvalReport report = Aggregate("policy", "train", results, took);
  char line[256];
  std::snprintf(line, sizeof line, "%lld,%.3f,%llu,%.2f,%.2f,%.2f,%.2f\n",
                static_cast<long long>(env_steps), wall_s, static_cast<unsigned long long>(version),
                report.reached_pct, report.crash_obstacle_pct, report.crash_floor_pct,
                report.failed_pct);
  if (csv_) {
    std::fputs(line, csv_.get());
    std::fflush(csv_.get());
  }
  return report;
}

}  // namespace dronerl
