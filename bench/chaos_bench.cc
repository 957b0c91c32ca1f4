// RunChaosBench: warm-up (rate before faults) -> a random fault every 2-5 s for `minutes`,
// each healed a few seconds later (restart, SIGCONT, peer gone) -> a fault-free recovery
// window (rate after) -> checkpoints verified, eval jobs counted from the learner's log.
#include "bench/chaos_bench.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <zmq.hpp>

#include "bench/bench_scratch.h"
#include "bench/learner_process.h"
#include "bench/netns_link.h"
#include "bench/wire_peers.h"
#include "common/app/config.h"
#include "common/base/build_info.h"
#include "common/base/json.h"
#include "common/base/resident_memory.h"
#include "common/rl/checkpoint.h"
#include "common/wire/wire.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One process of the cluster and its RSS baseline (taken 10 s after each start, so a
// restarted process is measured against itself).
struct Slot {
  std::string name;
  std::string role;  // "train", "eval"; "" for the learner
  ChildProcess* process = nullptr;
  Clock::time_point started = Clock::now();
  int64_t base_kb = -1;
  void Restarted() {
    started = Clock::now();
    base_kb = -1;
  }
  void Sample() {
    if (base_kb < 0 && SecondsSince(started) >= 10.0 && process && process->running())
      base_kb = ResidentKbOf(process->pid());
  }
};

// A peer on the control socket that sends a few messages over the size limit.
void SendOversized(const std::string& control, size_t bytes) {
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 500);
  socket.set(zmq::sockopt::sndtimeo, 1000);
  socket.connect(control);
  const std::string big(bytes, 'o');
  for (int i = 0; i < 3; ++i) (void)socket.send(zmq::buffer(big), zmq::send_flags::none);
}

// `jobs` one-route evaluation jobs on one connection, sent at once and never waited for (the
// learner refuses those beyond eval.max_jobs_per_client; the rest end at their deadline).
void SendEvalJobFlood(const std::string& control, int jobs) {
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 500);
  socket.set(zmq::sockopt::sndtimeo, 100);
  socket.connect(control);
  wire::Envelope job;
  job.mutable_eval_job()->set_agent("policy");
  job.mutable_eval_job()->set_route_set("train");
  job.mutable_eval_job()->add_route_ids(0);
  const std::string bytes = EncodeEnvelope(job);
  for (int i = 0; i < jobs; ++i) (void)socket.send(zmq::buffer(bytes), zmq::send_flags::none);
}

}  // namespace

ChaosBenchResult RunChaosBench(const ChaosBenchOptions& o) {
  const std::string bin = o.bin_dir.empty() ? ProgramDir() : o.bin_dir;
  // First, before any thread or socket: it moves this process into the cluster's namespace.
  std::unique_ptr<NetnsLink> link;
  if (o.cut_links) link = std::make_unique<NetnsLink>();
  const bool links = link && link->available();
  ScratchDir scratch;
  const std::string run_dir = (scratch.path / "run").string();
  std::vector<std::string> sets = {"train.total_env_steps=100000000000",
                                   "train.max_wall_s=100000",
                                   "train.log_every_s=2",
                                   "train.checkpoint_every_iters=500",
                                   "cluster.heartbeat_interval_ms=100",
                                   "cluster.heartbeat_liveness=5",
                                   "cluster.barrier_timeout_ms=1000",
                                   "cluster.max_message_mb=4",
                                   "cluster.min_workers=3",
                                   "eval.every_iters=300",
                                   "eval.routes_during_training=20",
                                   "eval.task_timeout_s=20"};
  // In the cluster's own namespace (nothing but loopback and the link), for the linked worker.
  if (links) sets.push_back("cluster.bind_host=0.0.0.0");
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  const Config config = LoadConfig(o.config_path, sets);
  // The schedule draws from these kinds (indices into kChaosFaultNames); a worker kill counts
  // twice, the commonest fault of a real cluster.
  std::vector<int> kinds;
  for (int k = 0; k < static_cast<int>(kChaosFaultNames.size()); ++k) {
    const bool wanted = o.faults.empty() || std::find(o.faults.begin(), o.faults.end(),
                                                      kChaosFaultNames[k]) != o.faults.end();
    if (!wanted || (kChaosFaultNames[k] == "cut_link" && !links)) continue;
    kinds.insert(kinds.end(), k == 0 ? 2 : 1, k);
  }
  for (const std::string& f : o.faults)
    if (std::find(kChaosFaultNames.begin(), kChaosFaultNames.end(), f) == kChaosFaultNames.end())
      throw std::runtime_error("unknown fault '" + f + "'");
  if (kinds.empty())
    throw std::runtime_error("no fault kind left to inject" +
                             (links ? std::string() : " (cut_link: " + link->reason() + ")"));
  ChaosBenchResult r;
  r.cut_links_unavailable = !o.cut_links ? "not asked for" : links ? "" : link->reason();
  r.minutes = o.minutes;
  r.recovery_s = o.recovery_s;
  r.checkpoint_every_iters = config.train.checkpoint_every_iters;
  std::mt19937 rng(o.seed);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };

  LearnerProcess learner = StartLearnerProcess(bin, o.config_path, sets, run_dir);
  // Restarts listen on the same control port, as a restarted service would.
  std::vector<std::string> resume_sets = sets;
  resume_sets.push_back("cluster.control_port=" +
                        learner.control.substr(learner.control.rfind(':') + 1));
  const std::string control = learner.control;
  // Worker 2 (a trainer) is the one behind the link: it dials the cluster's veth address.
  constexpr size_t kLinked = 2;
  auto start_worker = [&](size_t i) {
    const std::string role = i < 3 ? "train" : "eval";
    const std::string log = run_dir + "/worker-" + std::to_string(i) + ".out";
    if (!links || i != kLinked) return StartWorkerProcess(bin, control, o.envs, role, log);
    const std::string port = control.substr(control.rfind(':') + 1);
    return StartWorkerProcess(
        bin, "tcp://" + std::string(NetnsLink::kClusterAddress) + ":" + port, o.envs, role, log,
        [&](const std::vector<std::string>& argv) { return link->Wrap(argv); });
  };
  std::vector<std::unique_ptr<ChildProcess>> workers;
  std::vector<Slot> slots = {{"learner", "", &learner.process}};
  for (size_t i = 0; i < 4; ++i) {
    workers.push_back(std::make_unique<ChildProcess>(start_worker(i)));
    slots.push_back({"worker-" + std::to_string(i) + (i < 3 ? "-train" : "-eval"),
                     i < 3 ? "train" : "eval", workers.back().get()});
  }
  auto status = [&](wire::StatusReport* report) {
    return QueryLearnerStatus(learner.status, report);
  };
  auto rate_over = [&](double seconds) {
    wire::StatusReport a, b;
    for (int i = 0; i < 50 && !status(&a); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto t0 = Clock::now();
    while (SecondsSince(t0) < seconds) {
      for (auto& s : slots) s.Sample();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (!status(&b)) throw std::runtime_error("the learner stopped answering");
    return (b.env_steps() - a.env_steps()) / SecondsSince(t0);
  };

  wire::StatusReport report;
  const auto warm_deadline = Clock::now() + std::chrono::seconds(120);
  while (!(status(&report) && report.iteration() >= 20)) {
    if (Clock::now() > warm_deadline) throw std::runtime_error("the cluster never trained");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  r.steps_per_sec_before = rate_over(o.warmup_s);

  // Faults, each with its cure due at a time.
  struct Cure {
    Clock::time_point at;
    std::function<void()> apply;
  };
  std::vector<Cure> cures;
  std::vector<std::unique_ptr<WirePeer>> peers;
  auto last_learner_kill = Clock::now() - std::chrono::seconds(30);
  const auto fault_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(60.0 * o.minutes));
  auto next_fault = Clock::now();
  auto cure_due = [&](bool all) {
    for (auto it = cures.begin(); it != cures.end();) {
      if (all || Clock::now() >= it->at) {
        it->apply();
        it = cures.erase(it);
      } else {
        ++it;
      }
    }
  };
  auto later = [](double s) {
    return Clock::now() +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  while (Clock::now() < fault_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (auto& s : slots) s.Sample();
    cure_due(false);
    if (Clock::now() < next_fault) continue;
    next_fault = later(uniform(2.0, 5.0));
    const int kind = kinds[static_cast<size_t>(uniform(0, static_cast<double>(kinds.size())))];
    const size_t w = static_cast<size_t>(uniform(0, 4));  // a worker slot (3 = the eval one)
    ChildProcess& victim = *workers[w];
    switch (kind) {
      case 0: {  // kill -9 a worker, restart it a second later
        if (!victim.running()) continue;
        victim.Signal(SIGKILL);
        (void)victim.Wait(2000);
        ++r.worker_kills;
        cures.push_back({later(1.0), [&, w] {
                           *workers[w] = start_worker(w);
                           slots[w + 1].Restarted();
                         }});
        break;
      }
      case 1: {  // freeze a worker for 1-3 s
        if (!victim.running()) continue;
        victim.Signal(SIGSTOP);
        ++r.worker_stops;
        cures.push_back({later(uniform(1.0, 3.0)), [&, w] { workers[w]->Signal(SIGCONT); }});
        break;
      }
      case 2:
        peers.push_back(std::make_unique<WirePeer>(control, PeerMode::kGarbage));
        ++r.garbage_peers;
        break;
      case 3:
        SendOversized(control, (static_cast<size_t>(config.cluster.max_message_mb) << 20) * 3 / 2);
        ++r.oversized_peers;
        break;
      case 4:
        peers.push_back(
            std::make_unique<WirePeer>(control, PeerMode::kSilent, 2, config.a2c.n_steps));
        ++r.silent_peers;
        break;
      case 5:
        peers.push_back(
            std::make_unique<WirePeer>(control, PeerMode::kRejected, 2, config.a2c.n_steps));
        ++r.rejected_peers;
        break;
      case 8:
        peers.push_back(
            std::make_unique<WirePeer>(control, PeerMode::kTaskHoarder, 2, config.a2c.n_steps));
        ++r.task_hoarders;
        break;
      case 9:
        peers.push_back(std::make_unique<WirePeer>(control, PeerMode::kRehello, 2,
                                                   config.a2c.n_steps, 12, 100, 4000, true));
        ++r.rehello_peers;
        break;
      case 10:
        SendEvalJobFlood(control, 2000);
        ++r.eval_job_floods;
        break;
      case 6: {  // kill -9 the learner (at most every 30 s), then --resume at once
        if (SecondsSince(last_learner_kill) < 30.0) continue;
        wire::StatusReport before;
        const bool seen = status(&before);
        learner.process.Signal(SIGKILL);
        (void)learner.process.Wait(5000);
        last_learner_kill = Clock::now();
        ++r.learner_kills;
        const size_t log_at = ReadAll(run_dir + "/learner.out").size();
        LearnerProcess resumed = StartLearnerProcess(bin, o.config_path, resume_sets, run_dir,
                                                     /*resume=*/true);
        learner.process = std::move(resumed.process);
        learner.status = resumed.status;
        slots[0].Restarted();
        // "resumed from FILE: N env steps, iteration K"
        const std::string log = ReadAll(run_dir + "/learner.out").substr(log_at);
        const auto at = log.find("env steps, iteration ");
        if (seen && at != std::string::npos) {
          const long resumed_iteration = std::atol(log.c_str() + at + 21);
          r.lost_iterations_max = std::max(
              r.lost_iterations_max, static_cast<long>(before.iteration()) - resumed_iteration);
        }
        break;
      }
      case 7: {  // cut the linked worker's link for longer than the heartbeat time-out
        link->Cut();
        ++r.cut_links;
        cures.push_back({later(uniform(1.5, 4.0)), [&] { link->Restore(); }});
        break;
      }
    }
    ++r.faults_injected;
    if (peers.size() > 3) peers.erase(peers.begin());  // the oldest peer leaves
  }
  cure_due(/*all=*/true);
  peers.clear();
  // Let the learner drop the peers and the workers rejoin, then measure.
  std::this_thread::sleep_for(std::chrono::seconds(5));
  r.steps_per_sec_recovered = rate_over(o.recovery_s);
  r.throughput_recovered_pct = 100.0 * r.steps_per_sec_recovered / r.steps_per_sec_before;
  for (auto& s : slots) {
    if (s.base_kb < 0 || !s.process->running()) continue;
    const double growth = static_cast<double>(ResidentKbOf(s.process->pid()) - s.base_kb) / 1024;
    if (growth > r.rss_growth_mib || r.rss_growth_worst.empty()) {
      r.rss_growth_mib = growth;
      r.rss_growth_worst = s.name;
    }
  }
  for (auto& w : workers) w->Stop(3000);
  learner.process.Stop(10000);

  int loadable = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(run_dir) / "checkpoints", ec)) {
    if (entry.path().extension() != ".pb") continue;
    ++r.checkpoints_checked;
    proto::Checkpoint checkpoint;
    loadable += ReadCheckpointFile(entry.path(), &checkpoint).ok();
  }
  r.checkpoints_loadable_pct =
      r.checkpoints_checked ? 100.0 * loadable / r.checkpoints_checked : 0.0;
  std::istringstream log(ReadAll(run_dir + "/learner.out"));
  for (std::string line; std::getline(log, line);) {
    if (line.find("periodic evaluation (") == std::string::npos) continue;
    if (line.find("failed") != std::string::npos)
      ++r.eval_jobs_failed;
    else if (line.find("success") != std::string::npos)
      ++r.eval_jobs_completed;
  }
  // Each cut is longer than the heartbeat time-out: the linked worker notices and rejoins.
  std::istringstream linked(ReadAll(run_dir + "/worker-" + std::to_string(kLinked) + ".out"));
  for (std::string line; std::getline(linked, line);)
    r.linked_worker_reconnects += line.find("learner silent, reconnecting") != std::string::npos;
  const int jobs = r.eval_jobs_completed + r.eval_jobs_failed;
  r.eval_jobs_completed_pct = jobs ? 100.0 * r.eval_jobs_completed / jobs : 0.0;
  return r;
}

std::string ToJson(const ChaosBenchResult& r) {
  return JsonLine(Json{{"bench", "chaos"},
                       {"build", std::string(BuildLine())},
                       {"minutes", Fixed(r.minutes, 2)},
                       {"faults_injected", r.faults_injected},
                       {"faults",
                        {{"worker_kill9", r.worker_kills},
                         {"worker_sigstop", r.worker_stops},
                         {"garbage_peer", r.garbage_peers},
                         {"oversized_peer", r.oversized_peers},
                         {"silent_peer", r.silent_peers},
                         {"rejected_peer", r.rejected_peers},
                         {"learner_kill9_resume", r.learner_kills},
                         {"cut_link", r.cut_links},
                         {"task_hoarder_peer", r.task_hoarders},
                         {"rehello_peer", r.rehello_peers},
                         {"eval_job_flood", r.eval_job_floods}}},
                       {"cut_link_unavailable", r.cut_links_unavailable},
                       {"linked_worker_reconnects", r.linked_worker_reconnects},
                       {"steps_per_sec_before", Fixed(r.steps_per_sec_before, 0)},
                       {"steps_per_sec_recovered", Fixed(r.steps_per_sec_recovered, 0)},
                       {"recovery_window_s", Fixed(r.recovery_s, 0)},
                       {"throughput_recovered_pct", Fixed(r.throughput_recovered_pct, 1)},
                       {"rss_growth_mib", Fixed(r.rss_growth_mib, 2)},
                       {"rss_growth_worst", r.rss_growth_worst},
                       {"checkpoints_checked", r.checkpoints_checked},
                       {"checkpoints_loadable_pct", Fixed(r.checkpoints_loadable_pct, 1)},
                       {"lost_iterations_max", r.lost_iterations_max},
                       {"checkpoint_every_iters", r.checkpoint_every_iters},
                       {"eval_jobs_completed", r.eval_jobs_completed},
                       {"eval_jobs_failed", r.eval_jobs_failed},
                       {"eval_jobs_completed_pct", Fixed(r.eval_jobs_completed_pct, 1)}});
}

}  // namespace dronerl
