// RunOutsidePeersBench: one learner run; windows without and with the peer in turn, the status
// polled every 50 ms throughout.
#include "bench/outside_peers_bench.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>
#include <zmq.hpp>

#include "bench/bench_scratch.h"
#include "bench/learner_process.h"
#include "bench/wire_peers.h"
#include "common/app/config.h"
#include "common/base/build_info.h"
#include "common/base/json.h"
#include "common/wire/wire.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

wire::StatusReport StatusOrThrow(const std::string& endpoint) {
  wire::StatusReport report;
  if (!QueryLearnerStatus(endpoint, &report))
    throw std::runtime_error("the learner stopped answering");
  return report;
}

// Iterations per second over `seconds`, polling the status every 50 ms; each query's time
// goes into `latencies_ms` and the learner's RSS into `rss_peak`.
double Window(const std::string& status, double seconds, std::vector<double>* latencies_ms,
              double* rss_peak, const std::function<void()>& step = {}) {
  const auto t0 = Clock::now();
  const double first = StatusOrThrow(status).iteration();
  double last = first;
  while (SecondsSince(t0) < seconds) {
    if (step) step();
    const auto q = Clock::now();
    const wire::StatusReport s = StatusOrThrow(status);
    if (latencies_ms) latencies_ms->push_back(1000 * SecondsSince(q));
    if (rss_peak) *rss_peak = std::max(*rss_peak, s.rss_mib());
    last = s.iteration();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return (last - first) / SecondsSince(t0);
}

// 20,000 one-route EvalJobs on one DEALER, sent a few hundred per step, replies read.
class EvalFlood {
 public:
  explicit EvalFlood(const std::string& control) : socket_(context_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(control);
    wire::Envelope job;
    job.mutable_eval_job()->set_agent("policy");
    job.mutable_eval_job()->set_route_set("train");
    job.mutable_eval_job()->add_route_ids(0);
    bytes_ = EncodeEnvelope(job);
  }
  void Step() {
    for (int i = 0; i < 400 && sent_ < 20000; ++i)
      sent_ += socket_.send(zmq::buffer(bytes_), zmq::send_flags::dontwait).has_value();
    zmq::message_t reply;
    while (socket_.recv(reply, zmq::recv_flags::dontwait)) ++replies_;
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  std::string bytes_;
  int sent_ = 0, replies_ = 0;
};

}  // namespace

OutsidePeersBenchResult RunOutsidePeersBench(const OutsidePeersBenchOptions& o) {
  const std::vector<std::string> probes = {"eval-flood", "task-hoarder", "rehello",
                                           "rehello-reconnect"};
  if (std::find(probes.begin(), probes.end(), o.probe) == probes.end())
    throw std::runtime_error("unknown probe '" + o.probe +
                             "' (eval-flood, task-hoarder, rehello, rehello-reconnect)");
  const Config config = LoadConfig(o.config_path, o.sets);
  const std::string bin = o.bin_dir.empty() ? ProgramDir() : o.bin_dir;
  ScratchDir scratch;
  OutsidePeersBenchResult r;
  r.probe = o.probe;
  std::vector<std::string> sets = o.sets;
  sets.insert(sets.end(), {"train.total_env_steps=100000000000",
                           "train.max_wall_s=" + std::to_string(o.seconds + 4 * o.window_s + 180),
                           "train.checkpoint_every_iters=100000000", "train.log_every_s=1000"});
  const std::string run_dir = (scratch.path / "run").string();
  LearnerProcess learner = StartLearnerProcess(bin, o.config_path, sets, run_dir);
  const int envs = o.envs > 0 ? o.envs : config.train.num_envs;
  ChildProcess worker =
      StartWorkerProcess(bin, learner.control, envs, "train", run_dir + "/worker.out");
  const auto warm_deadline = Clock::now() + std::chrono::seconds(60);
  while (StatusOrThrow(learner.status).iteration() < 20) {
    if (Clock::now() > warm_deadline) throw std::runtime_error("the learner never trained");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  r.load_before = LoadAverage();
  const double rss_before = StatusOrThrow(learner.status).rss_mib();
  std::unique_ptr<WirePeer> peer;
  std::unique_ptr<EvalFlood> flood;
  const int beat = config.cluster.heartbeat_interval_ms;
  std::vector<double> latencies;
  double rss_peak = rss_before;
  for (double with_s = 0; with_s < o.seconds - 1e-9; with_s += o.window_s) {
    if (peer) peer->Pause(true);
    r.iterations_per_s_without.push_back(Window(learner.status, o.window_s, nullptr, nullptr));
    if (o.probe == "eval-flood") flood = std::make_unique<EvalFlood>(learner.control);
    if (!peer && o.probe == "task-hoarder")
      peer = std::make_unique<WirePeer>(learner.control, PeerMode::kTaskHoarder, 2,
                                        config.a2c.n_steps, 12, beat);
    if (!peer && (o.probe == "rehello" || o.probe == "rehello-reconnect"))
      peer = std::make_unique<WirePeer>(learner.control, PeerMode::kRehello, 2, config.a2c.n_steps,
                                        12, beat, 4000, o.probe == "rehello-reconnect");
    if (peer) peer->Pause(false);
    r.iterations_per_s_with.push_back(
        Window(learner.status, std::min(o.window_s, o.seconds - with_s), &latencies, &rss_peak,
               flood ? std::function<void()>([&] { flood->Step(); }) : std::function<void()>()));
    flood.reset();
  }
  const wire::StatusReport last = StatusOrThrow(learner.status);
  r.records = last.workers_size();
  r.jobs_refused = last.eval_jobs_refused();
  for (const auto& w : last.workers())
    if (w.host() == "wire-peer") r.peer_tasks_expired = w.tasks_expired();
  peer.reset();
  r.load_after = LoadAverage();
  worker.Stop(2000);
  learner.process.Stop(5000);
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  r.ratio = mean(r.iterations_per_s_with) / mean(r.iterations_per_s_without);
  std::sort(latencies.begin(), latencies.end());
  if (!latencies.empty()) {
    r.status_ms_max = latencies.back();
    r.status_ms_p99 = latencies[static_cast<size_t>(0.99 * (latencies.size() - 1))];
  }
  r.rss_growth_mib = rss_peak - rss_before;
  return r;
}

std::string ToJson(const OutsidePeersBenchResult& r) {
  Json with = Json::array(), without = Json::array();
  for (double w : r.iterations_per_s_with) with.push_back(Fixed(w, 1));
  for (double w : r.iterations_per_s_without) without.push_back(Fixed(w, 1));
  return JsonLine(Json{{"bench", "outside-peers"},
                       {"build", std::string(BuildLine())},
                       {"probe", r.probe},
                       {"iterations_per_s_without", without},
                       {"iterations_per_s_with", with},
                       {"ratio", Fixed(r.ratio, 3)},
                       {"status_ms_max", Fixed(r.status_ms_max, 1)},
                       {"status_ms_p99", Fixed(r.status_ms_p99, 1)},
                       {"rss_growth_mib", Fixed(r.rss_growth_mib, 1)},
                       {"records", r.records},
                       {"eval_jobs_refused", Fixed(r.jobs_refused, 0)},
                       {"peer_tasks_expired", r.peer_tasks_expired},
                       {"load_before", r.load_before},
                       {"load_after", r.load_after}});
}

}  // namespace dronerl
