// RunClusterBench: per point, a learner in its namespace, a relay per used host (with the
// relay), the workers spread host by host, a warm-up, then status and link counters sampled
// each second over the measured seconds.
#include "bench/cluster_bench.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "bench/bench_scratch.h"
#include "bench/broadcast_size.h"
#include "bench/emulated_cluster.h"
#include "bench/learner_process.h"
#include "common/app/config.h"
#include "common/app/status_client.h"
#include "common/base/build_info.h"
#include "common/base/json.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// The learner's status as JSON (fields by their proto names), or null when it does not answer.
Json StatusJson(const std::string& endpoint) {
  const StatusAnswer answer = QueryStatus(endpoint, 3000, 2);
  if (!answer.ok) return nullptr;
  Json json = Json::parse(answer.json, nullptr, /*allow_exceptions=*/false);
  return json.is_discarded() ? Json(nullptr) : json;
}

double Number(const Json& json, const char* key) {
  const auto it = json.find(key);
  return it != json.end() && it->is_number() ? it->get<double>() : 0.0;
}

// The machine's CPU time so far (all cores), busy and in all, from /proc/stat's first line.
struct CpuTime {
  double busy = 0, total = 0;
};
CpuTime MachineCpu() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  stat >> cpu;
  CpuTime t;
  double value = 0;
  for (int field = 0; field < 8 && stat >> value; ++field) {  // user nice system idle iowait ...
    t.total += value;
    if (field != 3 && field != 4) t.busy += value;
  }
  return t;
}

// A relay in host `host`'s namespace, its workers' endpoint read from its endpoint file.
ChildProcess StartRelay(const EmulatedCluster& cluster, int host, const std::string& bin,
                        const std::string& weights, const std::string& run_dir,
                        std::string* endpoint) {
  const std::string file = run_dir + "/relay-" + std::to_string(host) + ".endpoint";
  ChildProcess relay(
      cluster.Wrap(host, {bin + "/dronerl-relay", "--learner-weights", weights, "--bind-host",
                          "127.0.0.1", "--port", "0", "--endpoint-file", file}),
      run_dir + "/relay-" + std::to_string(host) + ".out");
  for (int i = 0; i < 1500 && endpoint->empty(); ++i) {
    if (!relay.running()) throw std::runtime_error("a relay exited at start (see " + file + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ifstream(file) >> *endpoint;
  }
  if (endpoint->empty()) throw std::runtime_error("a relay did not listen");
  return relay;
}

// One point: `hosts` hosts with `per_host` workers each.
ClusterPoint MeasurePoint(const ClusterBenchOptions& o, const EmulatedCluster& cluster,
                          const std::string& bin, int hosts, int per_host,
                          const std::filesystem::path& dir) {
  const int workers = hosts * per_host;
  const double wall_s = o.warmup_s + o.seconds + 600;  // ended by the bench, not by this
  std::vector<std::string> sets = LongRunSets(o.sets, wall_s);
  sets.push_back(std::string("cluster.bind_host=") + EmulatedCluster::kLearnerAddress);
  sets.push_back("cluster.min_workers=" + std::to_string(workers));
  LearnerProcess learner = StartLearnerProcess(bin, o.config_path, sets, dir.string());
  std::string error;
  const std::string weights = EndpointFromRunDir(dir.string(), "weights", &error);
  std::vector<ChildProcess> relays, children;
  std::vector<std::string> relay_endpoints(hosts);
  if (o.relay)
    for (int h = 0; h < hosts; ++h)
      relays.push_back(StartRelay(cluster, h, bin, weights, dir.string(), &relay_endpoints[h]));
  const Config config = LoadConfig(o.config_path, o.sets);
  for (int h = 0; h < hosts; ++h)
    for (int k = 0; k < per_host; ++k) {
      const bool straggler = workers > 1 && h == 0 && k == 0 && o.straggler_factor != 1.0;
      auto wrap = [&](std::vector<std::string> argv) {
        if (o.relay) argv.insert(argv.end(), {"--weights-endpoint", relay_endpoints[h]});
        if (straggler)
          argv.insert(argv.end(), {"--sim-latency-scale", std::to_string(o.straggler_factor)});
        return cluster.Wrap(h, argv);
      };
      const std::string log =
          (dir / ("worker-" + std::to_string(h) + "-" + std::to_string(k) + ".out")).string();
      children.push_back(
          StartWorkerProcess(bin, learner.control, config.train.num_envs, "train", log, wrap));
    }

  // Warm-up: every worker in, ten iterations, then warmup_s more.
  const auto give_up = Clock::now() + std::chrono::seconds(300);
  Json status;
  while (true) {
    status = StatusJson(learner.status);
    if (!status.is_null() && Number(status, "iteration") >= 10 &&
        Number(status, "workers_alive") >= workers)
      break;
    if (Clock::now() > give_up || !learner.process.running())
      throw std::runtime_error("the cluster of " + std::to_string(workers) +
                               " workers never trained (see " + dir.string() + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::this_thread::sleep_for(Seconds(o.warmup_s));

  // Measurement: the first and the last samples give the rates; every sample's last-window
  // means give the iteration's time split.
  const Json first = StatusJson(learner.status);
  const LinkCounters link0 = cluster.LearnerLink();
  const CpuTime cpu0 = MachineCpu();
  const auto t0 = Clock::now();
  ClusterPoint p;
  p.workers = workers;
  int samples = 0;
  Json last = first;
  while (Seconds(Clock::now() - t0).count() < o.seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    const Json now = StatusJson(learner.status);
    if (now.is_null()) throw std::runtime_error("the learner stopped answering");
    last = now;
    const Json& times = now["iteration_us"];
    p.waiting_us += Number(times, "waiting");
    p.collect_us += Number(times, "collect");
    p.update_us += Number(times, "update");
    p.publish_us += Number(times, "publish");
    ++samples;
  }
  const double elapsed = Seconds(Clock::now() - t0).count();
  const LinkCounters link1 = cluster.LearnerLink();
  const CpuTime cpu1 = MachineCpu();
  if (first.is_null() || samples == 0) throw std::runtime_error("no status during the measurement");
  for (double* mean : {&p.waiting_us, &p.collect_us, &p.update_us, &p.publish_us}) *mean /= samples;
  const double iteration_us = p.waiting_us + p.update_us + p.publish_us;
  p.machine_cpu_busy = (cpu1.busy - cpu0.busy) / std::max(1.0, cpu1.total - cpu0.total);
  p.update_share = iteration_us > 0 ? p.update_us / iteration_us : 0.0;
  const double steps = Number(last, "env_steps") - Number(first, "env_steps");
  p.iterations = Number(last, "iteration") - Number(first, "iteration");
  p.steps_per_sec = steps / elapsed;
  const double iterations = std::max(1.0, p.iterations);
  p.rows_per_iteration = steps / iterations;
  p.learner_egress_bytes_per_iteration =
      static_cast<double>(link1.tx_bytes - link0.tx_bytes) / iterations;
  p.learner_ingress_bytes_per_iteration =
      static_cast<double>(link1.rx_bytes - link0.rx_bytes) / iterations;
  p.stragglers_preempted =
      Number(last, "stragglers_preempted") - Number(first, "stragglers_preempted");
  p.rollout_spread_us_p50 = Number(last, "rollout_spread_us_p50");
  p.rollout_spread_us_p99 = Number(last, "rollout_spread_us_p99");

  for (auto& child : children) child.Stop(2000);
  for (auto& relay : relays) relay.Stop(2000);
  learner.process.Stop(5000);
  return p;
}

}  // namespace

ClusterBenchResult RunClusterBench(const ClusterBenchOptions& o) {
  ClusterBenchResult r;
  r.options = o;
  const Config config = LoadConfig(o.config_path, o.sets);  // a bad config fails before any host
  r.envs_per_worker = config.train.num_envs;
  r.broadcast_bytes = WeightsBroadcastBytes(config);
  EmulatedCluster cluster(o.hosts, o.link_mbit);
  if (!cluster.available()) {
    r.skipped = cluster.reason();
    return r;
  }
  const std::string bin = o.bin_dir.empty() ? ProgramDir() : o.bin_dir;
  const auto level = spdlog::get_level();
  spdlog::set_level(spdlog::level::warn);
  ScratchDir scratch;
  r.single_worker_steps_per_sec =
      MeasurePoint(o, cluster, bin, 1, 1, scratch.path / "single").steps_per_sec;
  for (int per_host : o.workers_per_host) {
    ClusterPoint p = MeasurePoint(o, cluster, bin, o.hosts, per_host,
                                  scratch.path / ("w" + std::to_string(o.hosts * per_host)));
    p.efficiency = p.steps_per_sec / (p.workers * r.single_worker_steps_per_sec);
    r.by_workers[p.workers] = p;
  }
  spdlog::set_level(level);
  return r;
}

std::string ToJson(const ClusterBenchResult& r) {
  Json by_workers = Json::object();
  for (const auto& [w, p] : r.by_workers)
    by_workers[std::to_string(w)] = {
        {"steps_per_sec", Fixed(p.steps_per_sec, 0)},
        {"efficiency", Fixed(p.efficiency, 3)},
        {"learner_egress_bytes_per_iteration", Fixed(p.learner_egress_bytes_per_iteration, 0)},
        {"learner_ingress_bytes_per_iteration", Fixed(p.learner_ingress_bytes_per_iteration, 0)},
        {"iteration_us",
         {{"waiting", Fixed(p.waiting_us, 0)},
          {"collect", Fixed(p.collect_us, 0)},
          {"update", Fixed(p.update_us, 0)},
          {"publish", Fixed(p.publish_us, 0)}}},
        {"update_share", Fixed(p.update_share, 3)},
        {"stragglers_preempted", Fixed(p.stragglers_preempted, 0)},
        {"rows_per_iteration", Fixed(p.rows_per_iteration, 1)},
        {"rollout_spread_us_p50", Fixed(p.rollout_spread_us_p50, 0)},
        {"rollout_spread_us_p99", Fixed(p.rollout_spread_us_p99, 0)},
        {"iterations", Fixed(p.iterations, 0)},
        {"machine_cpu_busy", Fixed(p.machine_cpu_busy, 3)}};
  const ClusterBenchOptions& o = r.options;
  Json json = {{"bench", "cluster"},
               {"build", std::string(BuildLine())},
               {"hosts", o.hosts},
               {"link_mbit", Fixed(o.link_mbit, 0)},
               {"relay", o.relay},
               {"straggler_factor", Fixed(o.straggler_factor, 2)},
               {"broadcast_bytes", Fixed(r.broadcast_bytes, 0)},
               {"envs_per_worker", r.envs_per_worker},
               {"single_worker_steps_per_sec", Fixed(r.single_worker_steps_per_sec, 0)},
               {"by_workers", by_workers},
               {"seconds_each", Fixed(o.seconds, 1)},
               {"sets", o.sets},
               {"emulation", "hosts are network namespaces on one machine, links veth + tbf"}};
  if (!r.skipped.empty()) json["skipped"] = r.skipped;
  return JsonLine(json);
}

}  // namespace dronerl
