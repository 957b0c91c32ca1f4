// RunSerialTraining: collect -> update -> report/checkpoint, until a stop criterion holds.
#include "learner/serial_trainer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/checkpoint.h"
#include "common/env_factory.h"
#include "learner/a2c_learner.h"
#include "learner/greedy_validation.h"
#include "learner/run_directory.h"
#include "learner/training_progress.h"
#include "learner/training_state.h"
#include "worker/rollout_collector.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

TrainResult RunSerialTraining(const Config& config, const TrainRunOptions& options) {
  const TrainOptions& train = config.train;
  std::vector<std::unique_ptr<Env>> envs;
  for (int e = 0; e < train.num_envs; ++e) envs.push_back(MakeEnv(config));
  const NetworkShape shape =
      ShapeFor(config.network, envs[0]->observation_size(), envs[0]->action_count());
  RolloutCollector collector(std::move(envs), config.a2c.n_steps, CollectorSeed(train.seed));
  A2CLearner learner(config.network, config.a2c, shape, train.seed, train.total_env_steps);

  RunDirectory run(options.run_dir, config, options.resume);
  CheckpointStore store(run.checkpoints(), train.keep_checkpoints);
  EpisodeWindow window(train.success_window);
  TrainingCounters counters;
  const std::string config_yaml = ConfigToYaml(config);

  if (options.resume) {
    proto::Checkpoint checkpoint;
    const auto path = store.LoadNewest(
        [&](const proto::Checkpoint& c) { return CheckCheckpointFits(c, learner); }, &checkpoint);
    if (!path)
      throw std::runtime_error("--resume: no loadable checkpoint in " + store.dir().string());
    RestoreCheckpoint(checkpoint, &learner, &counters, &window);
    collector.SetRngState(checkpoint.collector_rng());
    spdlog::info("resumed from {}: {} env steps, iteration {}", path->string(), learner.env_steps(),
                 counters.iterations);
  }
  spdlog::info("training {} (network {}), {} envs x {} steps, run dir {}", config.env.kind,
               shape.ToString(), train.num_envs, config.a2c.n_steps, run.path().string());

  MetricsCsv metrics(run.metrics_csv());
  GreedyValidation validation(config, run.path() / "greedy_eval.csv");
  TrainResult result;
  result.run_dir = run.path().string();
  Rollout rollout;
  A2CStats stats;
  const auto start = Clock::now();
  const double wall_before = counters.wall_s;
  auto last_log = start;
  int64_t steps_at_last_log = learner.env_steps();
  auto wall_now = [&] {
    return wall_before + std::chrono::duration<double>(Clock::now() - start).count();
  };
  auto save = [&] {
    counters.wall_s = wall_now();
    const auto path =
        store.Write(MakeCheckpoint(learner, counters, window, collector.RngState(), config_yaml),
                    counters.iterations);
    result.last_checkpoint = path.string();
  };

  while (true) {
    if (learner.env_steps() >= train.total_env_steps) {
      result.stop_reason = "total_env_steps";
    } else if (wall_now() >= train.max_wall_s) {
      result.stop_reason = "max_wall_s";
    } else if (window.full() && window.success_rate() >= train.target_success_rate) {
      result.stop_reason = "target_success_rate";
    }
    if (!result.stop_reason.empty()) break;

    collector.Collect(learner.net(), learner.normalizer(), learner.version(), &rollout);
    stats = learner.Update({&rollout, 1});
    ++counters.iterations;
    for (const EpisodeSummary& e : rollout.episodes) window.Add(e.episode_return, e.outcome);
    counters.episodes += static_cast<int64_t>(rollout.episodes.size());

    const auto now = Clock::now();
    const double since_log = std::chrono::duration<double>(now - last_log).count();
    if (since_log >= train.log_every_s) {
      MetricsRow row;
      row.env_steps = learner.env_steps();
      row.wall_s = wall_now();
      row.steps_per_sec = static_cast<double>(learner.env_steps() - steps_at_last_log) / since_log;
      row.mean_return = window.mean_return();
      row.success_rate = window.success_rate();
      row.stats = stats;
      metrics.Append(row);
      const double eta = std::min(static_cast<double>(train.total_env_steps - learner.env_steps()) /
                                      std::max(row.steps_per_sec, 1e-9),
                                  train.max_wall_s - row.wall_s);
      spdlog::info(
          "iter {} | steps {} | {:.0f} steps/s | return {:.2f} | success {:.1f}% ({} episodes) | "
          "entropy {:.3f} | ETA {}",
          counters.iterations, learner.env_steps(), row.steps_per_sec, row.mean_return,
          100.0 * row.success_rate, window.size(), stats.entropy, FormatDuration(eta));
      last_log = now;
      steps_at_last_log = learner.env_steps();
    }
    if (counters.iterations % train.checkpoint_every_iters == 0) save();
    if (validation.due(counters.iterations)) {
      const EvalReport report = validation.Run(learner.net(), learner.normalizer(),
                                               learner.version(), learner.env_steps(), wall_now());
      const bool best = report.reached_pct > validation.best_reached_pct();
      spdlog::info(
          "greedy on {} training routes: reached {:.1f}%, crash obstacle {:.1f}%, "
          "crash floor {:.1f}%, failed {:.1f}%{}",
          report.routes, report.reached_pct, report.crash_obstacle_pct, report.crash_floor_pct,
          report.failed_pct, best ? " (best so far)" : "");
      if (best) {
        validation.set_best_reached_pct(report.reached_pct);
        counters.wall_s = wall_now();
        store.WriteAs(MakeCheckpoint(learner, counters, window, collector.RngState(), config_yaml),
                      "best.pb");
      }
    }
  }
  save();
  result.env_steps = learner.env_steps();
  result.iterations = counters.iterations;
  result.episodes = counters.episodes;
  result.skipped_updates = learner.skipped_updates();
  result.wall_s = counters.wall_s;
  result.mean_return = window.mean_return();
  result.success_rate = window.success_rate();
  spdlog::info(
      "stopped ({}): {} env steps, {} iterations, {} episodes, {:.1f} s, mean return {:.2f}, "
      "success {:.1f}%, {} skipped updates, checkpoint {}",
      result.stop_reason, result.env_steps, result.iterations, result.episodes, result.wall_s,
      result.mean_return, 100.0 * result.success_rate, result.skipped_updates,
      result.last_checkpoint);
  return result;
}

}  // namespace dronerl
