// The learner process: binds its sockets and runs one event loop on the caller's thread. Data
// flow: control ROUTER -> ControlDispatcher (learner/control_dispatcher.h: decode, sender,
// body) -> membership, evaluation jobs (learner/pool_evaluation.h) and the TrainingLoop
// (learner/training_loop.h: barrier -> merged block -> TrainingSession update -> weights PUB);
// the status REP answers "status" with JSON (learner/status_builder.h) at any time. The
// sockets are learner/learner_sockets.h's; this file holds the poll loop, the heartbeats and
// the stop / drain / serve state machine.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <string_view>

#include "common/app/config.h"
#include "common/wire/wire.h"
#include "learner/control_dispatcher.h"
#include "learner/learner_clock.h"
#include "learner/learner_sockets.h"
#include "learner/metrics_server.h"
#include "learner/pool_evaluation.h"
#include "learner/status_builder.h"
#include "learner/training_loop.h"
#include "learner/training_session.h"
#include "learner/worker_registry.h"

namespace dronerl {

class LearnerServer : private ControlHandlers {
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
  std::string StatusReply(std::string_view request) const override;

 private:
  // Where the run is beyond training: the loop tells waiting from training before kServing.
  enum class Stage { kTraining, kServing, kDone };
  LearnerState State() const;
  int FailClosed();  // the ZAP handler stopped: close every socket, checkpoint, return 3
  void HandleStatus();
  void SendHeartbeats();
  void DropSilentWorkers();

  // ControlHandlers: what the control dispatcher hands on.
  Status OnHello(const std::string& identity, const wire::Hello& hello,
                 const std::string& key) override;
  void OnEvalJob(const std::string& identity, const wire::EvalJob& job) override;
  RolloutShape ExpectedRollout(const WorkerRecord& member) const override;
  void OnRollout(WorkerRecord& member, wire::Rollout&& rollout) override;
  void OnWeightsRequest(const std::string& identity) override;
  Status OnTaskResult(WorkerRecord& member, const wire::TaskResult& result) override;

  Config config_;
  TrainingSession session_;
  std::string run_dir_;
  WireLimits limits_;
  WorkerRegistry registry_;
  LearnerClock clock_;
  // Built once the sockets are (they hold references to them), torn down after them.
  std::unique_ptr<ControlDispatcher> dispatcher_;
  std::unique_ptr<PoolEvaluation> pool_eval_;  // evaluation jobs and periodic evaluation
  std::unique_ptr<TrainingLoop> loop_;

  LearnerSockets sockets_;
  LearnerEndpoints endpoints_;              // the sockets', and the metrics URL
  std::unique_ptr<MetricsServer> metrics_;  // its own thread; fed a status snapshot

  int64_t next_heartbeat_ms_ = 0;
  double check_drain_deadline_s_ = 0.0;  // training is over: the last check lands by then
  Stage stage_ = Stage::kTraining;
};

}  // namespace dronerl
