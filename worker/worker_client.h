// A training worker: DEALER to the learner's control socket + SUB to its weights (the learner's
// own, or a dronerl-relay's on this host: --weights-endpoint). hello -> welcome (config, worker
// id, env offset, weights) -> loop { wait for weights v, step E envs n_steps with the
// RolloutCollector, send one rollout tagged v, heartbeat }. With cluster.sync_fraction < 1 the
// learner may preempt a rollout (a Preempt for v): the worker then sends what it has, at least
// cluster.min_rollout_fraction of n_steps. A lost or restarted learner means new sockets,
// back-off and a new hello. Runs on the caller's thread.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <zmq.hpp>

#include "common/app/config.h"
#include "common/net/security_options.h"
#include "common/rl/policy_weights.h"
#include "common/rl/rollout_collector.h"
#include "common/wire/wire.h"
#include "worker/task_runner.h"

namespace dronerl {

struct WorkerOptions {
  std::string learner;  // the learner's control endpoint, tcp://HOST:PORT
  int envs = 0;         // 0 = the learner's train.num_envs
  wire::Role role = wire::ROLE_ANY;
  int hello_timeout_ms = 2000;   // no welcome within this: new socket, back-off, hello again
  int backoff_initial_ms = 100;  // reconnect back-off, doubling up to backoff_max_ms
  int backoff_max_ms = 2000;
  // Where the weights broadcasts come from: "" = the learner's own weights socket (the
  // welcome's port on the learner's host); else a dronerl-relay of this host, tcp://HOST:PORT.
  std::string weights_endpoint;
  // With security on and a relay: the relay's public key and this worker's secret key (the
  // relay's allow-list holds its public key). Empty: the learner's keys serve the relay too.
  CurveClientOptions weights_keys;
  // Multiplies the learner's env.sim_latency_ms for this worker only: an emulated slower
  // host (bench cluster's straggler). 1 = the config's latency.
  double sim_latency_scale = 1.0;
};

class WorkerClient {
 public:
  explicit WorkerClient(WorkerOptions options);
  ~WorkerClient();

  // Works until `stop` becomes true (a signal handler may set it); returns 0. Reconnects
  // after any learner loss. Throws only on errors no reconnect can cure (the learner's config
  // names an env this build cannot make).
  int Run(const std::atomic<bool>& stop);

  // Rollouts sent so far (for logs and tests).
  int64_t rollouts_sent() const { return rollouts_sent_; }

 private:
  enum class SessionEnd { kStopped, kLearnerLost, kRejected };

  bool Join(const std::atomic<bool>& stop);  // hello -> welcome; false on time-out or stop
  SessionEnd Serve(const std::atomic<bool>& stop);
  void ApplyWelcome(const wire::Welcome& welcome);
  void AdoptWeights(const wire::Weights& weights);
  // Reads every waiting control message into deferred_ (bad ones logged and dropped), noting
  // the newest version a Preempt names.
  void ReadControl();
  // One control message from the learner; false when it rejected this worker (hello again).
  bool HandleControl(const wire::Envelope& message);
  void CollectAndSend();
  void Send(wire::Envelope& envelope);
  int64_t NowMs() const;

  WorkerOptions options_;
  std::string learner_host_;  // HOST of options_.learner, used for the other endpoints
  WireLimits limits_;
  zmq::context_t context_;
  std::optional<zmq::socket_t> control_;
  std::optional<zmq::socket_t> weights_;

  // From the welcome.
  uint32_t worker_id_ = 0;
  std::string config_yaml_;
  Config config_;
  int64_t env_offset_ = -1;
  int envs_ = 0;
  int heartbeat_interval_ms_ = 500;
  int heartbeat_liveness_ = 6;
  std::string weights_endpoint_;

  std::unique_ptr<RolloutCollector> collector_;
  std::unique_ptr<TaskRunner> tasks_;  // evaluation tasks (worker/task_runner.h)
  std::unique_ptr<PolicySnapshot> policy_;
  std::unique_ptr<PolicySnapshot> spare_policy_;  // the previous version, reused for the next
  std::optional<uint64_t> last_rolled_version_;
  uint64_t learner_version_ = 0;
  std::deque<wire::Envelope> deferred_;        // read, not yet handled (e.g. during a rollout)
  std::optional<uint64_t> preempted_version_;  // the newest version a Preempt named
  std::vector<zmq::message_t> control_frames_;
  Rollout rollout_;
  wire::Envelope rollout_envelope_;
  int64_t rollouts_sent_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace dronerl
