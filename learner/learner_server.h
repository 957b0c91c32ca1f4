// The learner process's event loop: control ROUTER (hello, heartbeats, rollouts, weights
// requests, evaluation jobs and task results: learner/pool_evaluation.h) -> membership + rollout
// barrier -> TrainingSession update -> weights PUB; the status REP answers "status" with JSON at
// any time. Everything runs on the caller's thread.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>
#include <zmq.hpp>

#include "common/config/config.h"
#include "common/net/socket_security.h"
#include "common/net/wire.h"
#include "learner/metrics_server.h"
#include "learner/pool_evaluation.h"
#include "learner/rollout_barrier.h"
#include "learner/training_session.h"
#include "learner/worker_registry.h"

namespace dronerl {

struct LearnerEndpoints {
  std::string control;
  std::string weights;
  std::string status;
  std::string metrics;  // http://HOST:PORT/metrics, "" when cluster.metrics_port is -1
};

// Where the learner is, as status reports it.
enum class LearnerState {
  kWaitingForWorkers,  // before the first barrier has enough live training workers
  kTraining,
  kServing,  // training is over; evaluation jobs only (cluster.serve_after_training)
  kDone,
};
const char* LearnerStateName(LearnerState state);  // "waiting_for_workers", "training", ...

class LearnerServer {
 public:
  // Creates (or, with `resume`, continues) the run in `run_dir`, binds the three sockets on
  // cluster.bind_host and the configured ports, and writes RUN_DIR/endpoints.json and
  // RUN_DIR/config.yaml. Throws std::runtime_error / zmq::error_t on start-up failure.
  LearnerServer(const Config& config, const std::string& run_dir, bool resume);
  ~LearnerServer();

  const LearnerEndpoints& endpoints() const { return endpoints_; }

  // Serves and trains until the stop criteria are met (returns 0) or `stop` becomes true
  // (returns 0 after a final checkpoint); returns 3 when the ZAP handler has stopped
  // (security fails closed). Exceptions from the update propagate.
  int Run(const std::atomic<bool>& stop);

  // The status as the status socket answers it (JSON), and as a message (for /metrics).
  std::string StatusJson() const;
  wire::StatusReport StatusMessage() const;

  // The answer to one status-socket request: the JSON for "status", else a JSON error.
  std::string StatusReply(std::string_view request) const;

 private:
  int64_t NowMs() const;
  int FailClosed();  // the ZAP handler stopped: close every socket, checkpoint, return 3
  void HandleControl();
  void HandleStatus();
  void OnHello(const std::string& routing_id, const wire::Hello& hello, const std::string& key);
  RolloutShape ExpectedRollout(const WorkerRecord& worker) const;  // what its rollouts must be
  void OnRollout(WorkerRecord& worker, wire::Rollout&& rollout);
  void SendTo(const std::string& routing_id, wire::Envelope& envelope);
  void SendWeightsTo(const std::string& routing_id);
  void EncodeWeights();  // weights_message_ from the session's current version
  void PublishWeights();
  void SendHeartbeats();
  void DropSilentWorkers();
  void AdvanceBarrier();
  void StartDueCheck();  // the periodic check, once due and the previous one has landed
  void CountBadMessage(const std::string& peer, const std::string& problem);
  double WallS() const;

  Config config_;
  TrainingSession session_;
  std::string run_dir_;
  WireLimits limits_;
  WorkerRegistry registry_;
  RolloutBarrier barrier_;
  std::unique_ptr<PoolEvaluation> pool_eval_;  // evaluation jobs and periodic evaluation

  zmq::context_t context_;
  LearnerSecurity security_;  // before the sockets: its ZAP handler must outlive them
  zmq::socket_t control_;
  zmq::socket_t weights_;
  zmq::socket_t status_;
  LearnerEndpoints endpoints_;
  std::unique_ptr<MetricsServer> metrics_;  // its own thread; fed a status snapshot
  // The encoded Weights envelope of the current version, shared with libzmq while it sends.
  std::shared_ptr<const std::string> weights_message_;

  std::chrono::steady_clock::time_point start_;
  int64_t next_heartbeat_ms_ = 0;
  double check_drain_deadline_s_ = 0.0;  // training is over: the last check lands by then
  bool updated_ = false;  // this process has done an update (min_workers applies before)
  LearnerState state_ = LearnerState::kWaitingForWorkers;
  uint32_t bad_messages_ = 0;
  std::set<std::string> logged_peers_;  // peers whose bad message was logged already
  Rollout block_;                       // the barrier's rollouts merged, reused
  std::vector<zmq::message_t> frames_;
  // Iteration time split (status iteration_us): sums over the current window, the last
  // window's means.
  struct TimeSplit {
    double waiting = 0, collect = 0, update = 0, publish = 0;
    int64_t iterations = 0, rollouts = 0;
  };
  TimeSplit split_sums_;
  wire::IterationTimes split_means_;
  int64_t barrier_opened_us_ = 0;
  int64_t NowUs() const;
  // steps/s over a sliding window of about two seconds
  double rate_window_start_s_ = 0.0;
  int64_t rate_window_steps_ = 0;
  double steps_per_sec_ = 0.0;
};

}  // namespace dronerl
