// RunCapacityBench: measure a worker core, prepare rollouts, profile the learner's steps
// in-process, then drive a real learner with replaying peers over TCP loopback.
#include "bench/learner_capacity_bench.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <zmq.hpp>

#include "bench/bench_scratch.h"
#include "bench/broadcast_size.h"
#include "common/app/config.h"
#include "common/app/status_client.h"
#include "common/base/build_info.h"
#include "common/base/child_process.h"
#include "common/base/json.h"
#include "common/base/thread_team.h"
#include "common/net/zmq_sockets.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/policy_weights.h"
#include "common/rl/rollout_collector.h"
#include "common/sim/env_factory.h"
#include "common/wire/wire.h"
#include "learner/rollout_merge.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Replays prepared rollouts to a learner: P DEALER peers and one SUB; every new weights
// version gets one rollout from each peer, tagged with it.
class ReplayPeers {
 public:
  ReplayPeers(const std::string& control, int peers, int envs, std::vector<wire::Envelope> rollouts)
      : rollouts_(std::move(rollouts)) {
    SocketSettings settings;
    settings.linger_ms = 0;
    settings.send_timeout_ms = 2000;
    const std::string host = control.substr(0, control.rfind(':'));
    for (int p = 0; p < peers; ++p) {
      peers_.push_back(
          MakeSocket(context_, zmq::socket_type::dealer, SocketSide::kClient, settings));
      peers_.back().connect(control);
      wire::Envelope hello;
      hello.mutable_hello()->set_host("replay");
      hello.mutable_hello()->set_pid(getpid());
      hello.mutable_hello()->set_role(wire::ROLE_TRAIN);
      hello.mutable_hello()->set_envs(envs);
      Send(peers_.back(), EncodeEnvelope(hello));
      wire::Envelope welcome = Receive(peers_.back(), 10000);
      if (!welcome.has_welcome()) throw std::runtime_error("replay peer got no welcome");
      if (p == 0) {
        weights_.emplace(
            MakeSocket(context_, zmq::socket_type::sub, SocketSide::kClient, settings));
        weights_->set(zmq::sockopt::subscribe, "");
        const std::string w = welcome.welcome().weights_endpoint();
        weights_->connect(host + w.substr(w.rfind(':')));
      }
    }
  }

  // Serves versions until `seconds` pass.
  void Run(double seconds) {
    const auto start = Clock::now();
    uint64_t version = 0;
    bool sent_for_version = false;
    auto last_progress = Clock::now();
    while (Since(start) < seconds) {
      if (!sent_for_version) {
        for (size_t p = 0; p < peers_.size(); ++p) {
          wire::Envelope& e = rollouts_[(p + version) % rollouts_.size()];
          e.mutable_rollout()->set_policy_version(version);
          Send(peers_[p], EncodeEnvelope(e));
        }
        sent_for_version = true;
      }
      zmq::pollitem_t item{weights_->handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::chrono::milliseconds(20));
      zmq::message_t message;
      // Newer weights, from the broadcast or a reply on a peer's socket, start the next round.
      const auto drain = [&](zmq::socket_t& socket) {
        while (socket.recv(message, zmq::recv_flags::dontwait)) {
          wire::Envelope e;
          if (DecodeEnvelope(message.data(), message.size(), limits_, &e).ok() && e.has_weights() &&
              e.weights().version() > version) {
            version = e.weights().version();
            sent_for_version = false;
            last_progress = Clock::now();
          }
        }
      };
      drain(*weights_);
      for (auto& peer : peers_) drain(peer);  // heartbeats and replies; keep the peers heard
      if (Since(last_progress) > 0.1) {       // a missed broadcast: ask, and keep heartbeating
        for (auto& peer : peers_) {
          wire::Envelope request;
          request.mutable_weights_request()->set_have_version(version);
          Send(peer, EncodeEnvelope(request));
        }
        last_progress = Clock::now();
      }
    }
  }

 private:
  static void Send(zmq::socket_t& socket, const std::string& bytes) {
    (void)socket.send(zmq::buffer(bytes), zmq::send_flags::none);
  }
  wire::Envelope Receive(zmq::socket_t& socket, int timeout_ms) {
    wire::Envelope e;
    const auto start = Clock::now();
    while (Since(start) * 1000 < timeout_ms) {
      zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::chrono::milliseconds(50));
      zmq::message_t message;
      if (socket.recv(message, zmq::recv_flags::dontwait) &&
          DecodeEnvelope(message.data(), message.size(), limits_, &e).ok() && e.has_welcome())
        return e;
    }
    return e;
  }

  zmq::context_t context_{1};
  WireLimits limits_;
  std::vector<zmq::socket_t> peers_;
  std::optional<zmq::socket_t> weights_;
  std::vector<wire::Envelope> rollouts_;
};

// The learner's steps for one iteration of P rollouts, in this process, on `threads` threads:
// decode + check, merge, update, weights encode.
void Profile(const Config& config, const std::vector<wire::Envelope>& prepared, int peers,
             int envs_per_peer, const NetworkShape& shape, int threads, CapacityBenchResult* r,
             CapacityByThreads* row) {
  A2CLearner learner(config.network, config.a2c, shape, config.train.seed,
                     config.train.total_env_steps, threads);
  WireLimits limits;
  const RolloutShape rollout_shape{envs_per_peer, config.a2c.n_steps, shape.obs_size,
                                   shape.action_count};
  std::vector<std::string> messages;
  for (int p = 0; p < peers; ++p) {
    wire::Envelope e = prepared[p % prepared.size()];
    messages.push_back(EncodeEnvelope(e));
  }
  // As the learner holds them: each rollout as decoded (checked against the shape in the
  // decode), then merged straight from the messages. One envelope per peer, decoded into
  // afresh each iteration, as the learner's barrier holds one message per member.
  std::vector<wire::Envelope> received(peers);
  std::vector<const wire::Rollout*> parts(peers);
  Rollout merged;
  double decode = 0, merge = 0, update = 0, encode = 0;
  int iterations = 0;
  const auto start = Clock::now();
  while (Since(start) < 2.0 || iterations < 3) {
    auto t = Clock::now();
    for (int p = 0; p < peers; ++p) {
      const Status decoded = DecodeEnvelope(messages[p].data(), messages[p].size(), limits,
                                            rollout_shape, &received[p]);
      if (!decoded.ok()) throw std::runtime_error("prepared rollout failed its checks");
      parts[p] = &received[p].rollout();
    }
    decode += Since(t);
    t = Clock::now();
    MergeRollouts(parts, &merged);
    merge += Since(t);
    t = Clock::now();
    learner.Update(merged);
    update += Since(t);
    t = Clock::now();
    wire::Envelope weights;
    *weights.mutable_weights()->mutable_policy() =
        ToProto(learner.net(), learner.normalizer(), learner.version(), /*actor_only=*/true);
    const std::string bytes = EncodeEnvelope(weights);
    encode += Since(t);
    ++iterations;
  }
  r->update_threads = learner.update_threads();
  r->decode_us = 1e6 * decode / iterations;
  r->merge_us = 1e6 * merge / iterations;
  r->update_us = 1e6 * update / iterations;
  r->weights_encode_us = 1e6 * encode / iterations;
  r->profile_steps_per_sec =
      static_cast<double>(merged.env_steps()) * iterations / (decode + merge + update + encode);
  // Forward: every layer's in x out multiply-adds; backward: as many for the weight
  // gradients, and again for the input gradients of every layer but the first.
  double macs = 0.0;
  for (const Mlp* mlp : {&learner.net().actor(), &learner.net().critic()})
    for (size_t l = 0; l < mlp->layers().size(); ++l) {
      const double layer = static_cast<double>(mlp->layers()[l].in) * mlp->layers()[l].out;
      macs += (l == 0 ? 2.0 : 3.0) * layer;
    }
  r->update_flops_per_env_step = 2.0 * macs;
  r->update_gflop_per_sec = r->update_flops_per_env_step * static_cast<double>(merged.env_steps()) /
                            (r->update_us * 1e-6) * 1e-9;
  row->update_us = r->update_us;
  row->profile_steps_per_sec = r->profile_steps_per_sec;
}

// End to end: a real learner process on `threads` update threads, fed by replaying peers.
double EndToEnd(const CapacityBenchOptions& o, int envs_per_peer, int threads,
                const std::vector<wire::Envelope>& prepared, const std::filesystem::path& dir) {
  const std::string bin = o.bin_dir.empty() ? ProgramDir() : o.bin_dir;
  std::filesystem::create_directories(dir);
  std::vector<std::string> args = {bin + "/dronerl-learner", "--config", o.config_path, "--run-dir",
                                   dir.string()};
  std::vector<std::string> sets = o.sets;
  sets.insert(sets.end(), {"train.total_env_steps=100000000000",
                           "train.max_wall_s=" + std::to_string(o.seconds + 60),
                           "train.checkpoint_every_iters=100000000", "train.log_every_s=1000",
                           "cluster.min_workers=" + std::to_string(o.peers)});
  if (threads > 0) sets.push_back("cluster.learner_threads=" + std::to_string(threads));
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  ChildProcess learner_process(args, (dir / "learner.out").string());
  std::string control, status, error;
  for (int i = 0; i < 1000 && control.empty(); ++i) {
    if (!learner_process.running()) throw std::runtime_error("the learner exited at start");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    control = EndpointFromRunDir(dir.string(), "control", &error);
    status = EndpointFromRunDir(dir.string(), "status", &error);
  }
  if (control.empty()) throw std::runtime_error("the learner did not listen: " + error);
  ReplayPeers peers(control, o.peers, envs_per_peer, prepared);
  peers.Run(0.5);  // warm-up
  auto steps = [&] {
    const StatusAnswer answer = QueryStatus(status, 2000, 2);
    wire::StatusReport report;
    if (!answer.ok || !ParseStatusJson(answer.json, &report, &error))
      throw std::runtime_error("the learner did not answer its status");
    return report.env_steps();
  };
  const double steps0 = steps();
  const auto t0 = Clock::now();
  peers.Run(o.seconds);
  const double steps1 = steps();
  const double rate = (steps1 - steps0) / Since(t0);
  learner_process.Stop(5000);
  return rate;
}

}  // namespace

CapacityBenchResult RunCapacityBench(const CapacityBenchOptions& o) {
  const Config config = LoadConfig(o.config_path, o.sets);
  std::vector<int> thread_counts = o.threads;
  if (thread_counts.empty()) thread_counts.push_back(config.cluster.learner_threads);
  int most_threads = 1;
  for (int t : thread_counts) most_threads = std::max(most_threads, ThreadTeam::Resolve(t));
  // Enough rows that every thread has several 64-row chunks: 64 envs x n_steps per peer for
  // every four threads (4 peers x 64 envs x 8 steps = 32 chunks up to 4 threads).
  const int envs_per_peer = o.envs_per_peer > 0 ? o.envs_per_peer : 64 * ((most_threads + 3) / 4);
  CapacityBenchResult r;
  r.peers = o.peers;
  r.envs_per_peer = envs_per_peer;
  r.n_steps = config.a2c.n_steps;

  // 1. One worker core: a collector of envs_per_peer envs with the initial policy.
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(envs_per_peer);
  for (int e = 0; e < envs_per_peer; ++e) envs.push_back(MakeEnv(config.env));
  const int obs_size = envs[0]->observation_size();
  const int action_count = envs[0]->action_count();
  const NetworkShape shape =
      ShapeFor(config.network, obs_size, action_count, envs[0]->actor_observation_size());
  RolloutCollector collector(std::move(envs), config.a2c.n_steps, config.train.seed, 0);
  A2CLearner initial(config.network, config.a2c, shape, config.train.seed,
                     config.train.total_env_steps, 1);
  Rollout rollout;
  collector.Collect(initial.net(), initial.normalizer(), 0, &rollout);  // warm-up
  int64_t collected = 0;
  const auto collect_start = Clock::now();
  std::vector<wire::Envelope> prepared;
  while (Since(collect_start) < 1.5) {
    collector.Collect(initial.net(), initial.normalizer(), 0, &rollout);
    collected += rollout.env_steps();
    if (prepared.size() < 8) {
      prepared.emplace_back();
      RolloutToWire(rollout, prepared.back().mutable_rollout());
    }
  }
  r.worker_core_steps_per_sec = static_cast<double>(collected) / Since(collect_start);

  // 2. Bytes on the wire.
  const std::string rollout_bytes = EncodeEnvelope(prepared[0]);
  r.rollout_message_bytes = static_cast<double>(rollout_bytes.size());
  r.rollout_bytes_per_env_step = r.rollout_message_bytes / static_cast<double>(rollout.env_steps());
  r.weights_broadcast_bytes = WeightsBroadcastBytes(config);
  r.weights_bytes_per_env_step =
      r.weights_broadcast_bytes / static_cast<double>(rollout.env_steps() * o.peers);

  // 3. Per thread count, one after the other: the in-process profile, then a real learner.
  ScratchDir scratch;
  for (int threads : thread_counts) {
    CapacityByThreads row;
    row.threads = ThreadTeam::Resolve(threads);
    Profile(config, prepared, o.peers, envs_per_peer, shape, threads, &r, &row);
    row.learner_steps_per_sec = EndToEnd(o, envs_per_peer, threads, prepared,
                                         scratch.path / ("threads-" + std::to_string(threads)));
    r.learner_steps_per_sec = row.learner_steps_per_sec;
    r.by_threads.push_back(row);
  }
  r.ratio = r.learner_steps_per_sec / r.worker_core_steps_per_sec;
  r.thread_scaling =
      r.by_threads.back().learner_steps_per_sec / r.by_threads.front().learner_steps_per_sec;
  r.update_thread_scaling = r.by_threads.front().update_us / r.by_threads.back().update_us;
  return r;
}

std::string ToJson(const CapacityBenchResult& r) {
  // {"1": x, "2": y}: one member per thread count, in the order asked.
  auto by_threads = [&](double CapacityByThreads::*field, int decimals) {
    Json out = Json::object();
    for (const CapacityByThreads& t : r.by_threads)
      out[std::to_string(t.threads)] = Fixed(t.*field, decimals);
    return out;
  };
  return JsonLine(
      Json{{"bench", "learner-capacity"},
           {"build", std::string(BuildLine())},
           {"learner_steps_per_sec", Fixed(r.learner_steps_per_sec, 0)},
           {"worker_core_steps_per_sec", Fixed(r.worker_core_steps_per_sec, 0)},
           {"ratio", Fixed(r.ratio, 2)},
           {"peers", r.peers},
           {"envs_per_peer", r.envs_per_peer},
           {"n_steps", r.n_steps},
           {"profile_us_per_iteration",
            {{"decode_check", Fixed(r.decode_us, 1)},
             {"merge", Fixed(r.merge_us, 1)},
             {"a2c_update", Fixed(r.update_us, 1)},
             {"weights_encode", Fixed(r.weights_encode_us, 1)}}},
           {"profile_steps_per_sec", Fixed(r.profile_steps_per_sec, 0)},
           {"rollout_message_bytes", Fixed(r.rollout_message_bytes, 0)},
           {"rollout_bytes_per_env_step", Fixed(r.rollout_bytes_per_env_step, 1)},
           {"weights_broadcast_bytes", Fixed(r.weights_broadcast_bytes, 0)},
           {"weights_bytes_per_env_step", Fixed(r.weights_bytes_per_env_step, 2)},
           {"update_threads", r.update_threads},
           {"update_flops_per_env_step", Fixed(r.update_flops_per_env_step, 0)},
           {"update_gflop_per_sec", Fixed(r.update_gflop_per_sec, 1)},
           {"gflop_per_sec_for_8x",
            Fixed(8.0 * r.worker_core_steps_per_sec * r.update_flops_per_env_step * 1e-9, 1)},
           {"learner_steps_per_sec_by_threads",
            by_threads(&CapacityByThreads::learner_steps_per_sec, 0)},
           {"update_us_by_threads", by_threads(&CapacityByThreads::update_us, 1)},
           {"profile_steps_per_sec_by_threads",
            by_threads(&CapacityByThreads::profile_steps_per_sec, 0)},
           {"thread_scaling", Fixed(r.thread_scaling, 3)},
           {"update_thread_scaling", Fixed(r.update_thread_scaling, 3)}});
}

}  // namespace dronerl
