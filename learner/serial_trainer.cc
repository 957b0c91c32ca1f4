// RunSerialTraining: collect -> TrainingSession::Update -> log, greedy check, until a stop
// criterion holds. Everything but collecting is the distributed learner's own session.
#include "learner/serial_trainer.h"

#include <spdlog/spdlog.h>

#include "common/rl/rollout_collector.h"
#include "common/sim/env_factory.h"
#include "learner/greedy_validation.h"
#include "learner/training_session.h"

namespace dronerl {

TrainResult RunSerialTraining(const Config& config, const TrainRunOptions& options) {
  const TrainOptions& train = config.train;
  // Serial mode stays on one thread: its cores are the collector's and the update's in turn.
  TrainingSession session(config, options.run_dir, options.resume, /*learner_threads=*/1);
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(train.num_envs);
  for (int e = 0; e < train.num_envs; ++e) envs.push_back(MakeEnv(config.env));
  RolloutCollector collector(std::move(envs), config.a2c.n_steps, CollectorSeed(train.seed));
  // Serial mode is one host with one simulator: it waits per decision step as a worker does,
  // so that serial and distributed runs of a slow simulator compare like for like.
  collector.SetSimulatorLatency(MakeSimulatorLatency(config.env, train.seed, 0));
  if (!session.resumed_collector_rng().empty())
    collector.SetRngState(session.resumed_collector_rng());
  session.SetCollectorRngSource([&collector] { return collector.RngState(); });
  spdlog::info("training {} (network {}), {} envs x {} steps, run dir {}", config.env.kind,
               session.learner().net().shape().ToString(), train.num_envs, config.a2c.n_steps,
               session.run_dir().string());

  GreedyValidation validation(config, session.run_dir() / "greedy_eval.csv");
  TrainResult result;
  result.run_dir = session.run_dir().string();
  Rollout rollout;
  while ((result.stop_reason = session.StopReason()).empty()) {
    const A2CLearner& learner = session.learner();
    collector.Collect(learner.net(), learner.normalizer(), learner.version(), &rollout);
    session.Update(rollout);
    session.MaybeLog();
    if (validation.due(session.iterations())) {
      session.HoldBestCandidate();
      const EvalReport report =
          validation.Run(learner.net(), learner.normalizer(), learner.version(),
                         learner.env_steps(), session.wall_s());
      const bool best = report.reached_pct / 100.0 > session.best_eval_rate();
      spdlog::info(
          "{} on {} training routes: reached {:.1f}%, crash obstacle {:.1f}%, "
          "crash floor {:.1f}%, failed {:.1f}%{}",
          config.eval.sample_actions ? "sampled" : "greedy", report.routes, report.reached_pct,
          report.crash_obstacle_pct, report.crash_floor_pct, report.failed_pct,
          best ? " (best so far)" : "");
      session.NoteEvalSuccess(report.reached_pct / 100.0);
    }
  }
  (void)session.SaveCheckpoint();  // a failure is logged; the run's earlier checkpoints stay
  session.MaybeLog(/*force=*/true);
  result.last_checkpoint = session.last_checkpoint();
  result.env_steps = session.env_steps();
  result.iterations = session.iterations();
  result.episodes = session.episodes();
  result.skipped_updates = session.skipped_updates();
  result.wall_s = session.wall_s();
  result.mean_return = session.window().mean_return();
  result.success_rate = session.window().success_rate();
  spdlog::info(
      "stopped ({}): {} env steps, {} iterations, {} episodes, {:.1f} s, mean return {:.2f}, "
      "success {:.1f}%, {} skipped updates, checkpoint {}",
      result.stop_reason, result.env_steps, result.iterations, result.episodes, result.wall_s,
      result.mean_return, 100.0 * result.success_rate, result.skipped_updates,
      result.last_checkpoint);
  return result;
}

}  // namespace dronerl
