// RunSilentPeerBench: one learner run; env steps/s over `seconds` with the real worker alone,
// then a silent peer joins, and once the status shows it lagging, the same again.
#include "bench/silent_peer_bench.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "bench/bench_scratch.h"
#include "bench/learner_process.h"
#include "bench/wire_peers.h"
#include "common/app/config.h"
#include "common/base/build_info.h"
#include "common/base/json.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

wire::StatusReport StatusOrThrow(const std::string& endpoint) {
  wire::StatusReport report;
  if (!QueryLearnerStatus(endpoint, &report))
    throw std::runtime_error("the learner stopped answering");
  return report;
}

double MeasureRate(const std::string& endpoint, double seconds) {
  const wire::StatusReport before = StatusOrThrow(endpoint);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const wire::StatusReport after = StatusOrThrow(endpoint);
  return (after.env_steps() - before.env_steps()) /
         std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

SilentPeerBenchResult RunSilentPeerBench(const SilentPeerBenchOptions& o) {
  const Config config = LoadConfig(o.config_path, o.sets);
  const std::string bin = o.bin_dir.empty() ? ProgramDir() : o.bin_dir;
  ScratchDir scratch;
  SilentPeerBenchResult r;
  r.envs = o.envs > 0 ? o.envs : config.train.num_envs;
  r.seconds = o.seconds;
  r.barrier_timeout_ms = config.cluster.barrier_timeout_ms;
  r.max_missed_barriers = config.cluster.max_missed_barriers;
  std::vector<std::string> sets = o.sets;
  const double wall =
      4 * o.seconds + 3.0 * r.barrier_timeout_ms * r.max_missed_barriers / 1000 + 120;
  sets.insert(
      sets.end(),
      {"train.total_env_steps=100000000000", "train.max_wall_s=" + std::to_string(wall),
       "train.checkpoint_every_iters=100000000", "train.log_every_s=1000", "eval.every_iters=0"});
  const std::string run_dir = (scratch.path / "run").string();
  LearnerProcess learner = StartLearnerProcess(bin, o.config_path, sets, run_dir);
  ChildProcess worker =
      StartWorkerProcess(bin, learner.control, r.envs, "train", run_dir + "/worker.out");
  const auto warm_deadline = Clock::now() + std::chrono::seconds(60);
  while (StatusOrThrow(learner.status).iteration() < 20) {
    if (Clock::now() > warm_deadline) throw std::runtime_error("the learner never trained");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  r.steps_per_sec_without = MeasureRate(learner.status, o.seconds);

  const auto joined = Clock::now();
  WirePeer peer(learner.control, PeerMode::kSilent, /*envs=*/2, config.a2c.n_steps,
                /*obs_size=*/12, config.cluster.heartbeat_interval_ms / 2);
  const auto lag_deadline =
      joined + std::chrono::milliseconds(3 * r.barrier_timeout_ms * r.max_missed_barriers + 10000);
  uint32_t seen_at = 0;  // the iteration at which the status first showed the peer
  for (;;) {
    const wire::StatusReport report = StatusOrThrow(learner.status);
    bool lagging = false, seen = false;
    for (const auto& w : report.workers()) {
      lagging |= w.alive() && w.lagging();
      seen |= w.alive() && w.host() == "wire-peer";
    }
    if (lagging) break;
    // A peer that never delivered is no barrier member (learner/barrier_lag.h): once 10
    // iterations have closed beside it, it costs what it will cost.
    if (seen && seen_at == 0) seen_at = report.iteration() + 1;
    if (seen_at != 0 && report.iteration() >= seen_at + 10) break;
    if (Clock::now() > lag_deadline) break;  // reported as peer_lagging false
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.seconds_to_lag = std::chrono::duration<double>(Clock::now() - joined).count();
  r.steps_per_sec_with = MeasureRate(learner.status, o.seconds);
  const wire::StatusReport last = StatusOrThrow(learner.status);
  for (const auto& w : last.workers()) {
    if (w.host() != "wire-peer") continue;
    r.peer_lagging = w.lagging();
    r.peer_missed_barriers = w.barriers_missed();
  }
  peer.Stop();
  worker.Stop(2000);
  learner.process.Stop(5000);
  r.ratio = r.steps_per_sec_with / r.steps_per_sec_without;
  return r;
}

std::string ToJson(const SilentPeerBenchResult& r) {
  return JsonLine(Json{{"bench", "silent-peer"},
                       {"build", std::string(BuildLine())},
                       {"steps_per_sec_without", Fixed(r.steps_per_sec_without, 0)},
                       {"steps_per_sec_with", Fixed(r.steps_per_sec_with, 0)},
                       {"ratio", Fixed(r.ratio, 3)},
                       {"seconds_to_lag", Fixed(r.seconds_to_lag, 2)},
                       {"peer_lagging", r.peer_lagging},
                       {"peer_missed_barriers", r.peer_missed_barriers},
                       {"barrier_timeout_ms", r.barrier_timeout_ms},
                       {"max_missed_barriers", r.max_missed_barriers},
                       {"envs", r.envs},
                       {"seconds_each", Fixed(r.seconds, 1)}});
}

}  // namespace dronerl
