// LearnerServer: one poll loop over the control and status sockets, heartbeats
// and silence checks on a fixed interval, and the stop / drain / serve states.
#include "learner/learner_server.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>

#include "common/base/json.h"
#include "common/base/log_text.h"
#include "common/net/zmq_sockets.h"
#include "common/rl/checkpoint.h"

namespace dronerl {
namespace {

constexpr int kMaxStatusPerPoll = 256;  // as the control socket's turn: the loop moves on

}  // namespace

LearnerServer::LearnerServer(const Config& config, const std::string& run_dir, bool resume)
    : config_(config),
      session_(config, run_dir, resume),
      run_dir_(session_.run_dir().string()),
      sockets_(config, static_cast<int64_t>(config.cluster.max_message_mb) << 20),
      endpoints_(sockets_.endpoints()) {
  const auto& c = config_.cluster;
  limits_.max_message_bytes = static_cast<size_t>(c.max_message_mb) << 20;
  // Bounds from this run's own config: a peer's rollout can hold no more steps, observations
  // or parameters than a real one, checked before anything is parsed (wire_bounds.h).
  limits_.max_n_steps = config_.a2c.n_steps;
  limits_.max_obs_size = session_.obs_size();
  limits_.max_policy_params =
      static_cast<int64_t>(ActorCritic::ParamCount(session_.learner().net().shape()));
  limits_.max_abs_observation = config_.a2c.max_abs_observation;
  limits_.max_abs_reward = config_.a2c.max_abs_reward;
  limits_.allow_learner_bodies = false;
  if (c.metrics_port >= 0) {
    const std::string host = !c.metrics_bind_host.empty() ? c.metrics_bind_host
                             : config_.security.enabled   ? "127.0.0.1"
                                                          : c.bind_host;
    if (host != "127.0.0.1" && host != "localhost")
      spdlog::warn("metrics on {}: plain HTTP, readable by anyone who reaches that address", host);
    metrics_ = std::make_unique<MetricsServer>(host, c.metrics_port, session_.run_dir().string());
    endpoints_.metrics = metrics_->url();
  }

  WriteFileAtomically(session_.run_dir() / "endpoints.json",
                      JsonLine(Json{{"control", endpoints_.control},
                                    {"weights", endpoints_.weights},
                                    {"status", endpoints_.status},
                                    {"metrics", endpoints_.metrics}}) +
                          "\n");
  std::cout << "learner control " << endpoints_.control << " weights " << endpoints_.weights
            << " status " << endpoints_.status << " metrics " << endpoints_.metrics << std::endl;

  ControlHandlers& handlers = *this;  // a private base: named here, inside the class
  dispatcher_ = std::make_unique<ControlDispatcher>(sockets_.control(), limits_, registry_,
                                                    sockets_.security(), handlers, clock_);
  pool_eval_ =
      std::make_unique<PoolEvaluation>(config_, [this](const std::string& id, wire::Envelope& e) {
        dispatcher_->SendTo(id, EncodeEnvelope(e));
      });
  loop_ = std::make_unique<TrainingLoop>(
      config_, session_, registry_, *pool_eval_, sockets_.weights(), clock_,
      [this](const std::string& id, const std::string& bytes) { dispatcher_->SendTo(id, bytes); });
}

LearnerServer::~LearnerServer() = default;

LearnerState LearnerServer::State() const {
  if (stage_ == Stage::kServing) return LearnerState::kServing;
  if (stage_ == Stage::kDone) return LearnerState::kDone;
  return loop_->waiting_for_workers() ? LearnerState::kWaitingForWorkers : LearnerState::kTraining;
}

int LearnerServer::Run(const std::atomic<bool>& stop) {
  const auto& c = config_.cluster;
  zmq::pollitem_t items[] = {{sockets_.control().handle(), 0, ZMQ_POLLIN, 0},
                             {sockets_.status().handle(), 0, ZMQ_POLLIN, 0}};
  std::string stop_reason;
  while (!stop.load()) {
    if (sockets_.security().failed()) return FailClosed();
    Poll(items, 2, std::chrono::milliseconds(std::min(c.heartbeat_interval_ms, 50)));
    if (items[0].revents & ZMQ_POLLIN) dispatcher_->HandleTurn();
    if (items[1].revents & ZMQ_POLLIN) HandleStatus();
    // libzmq finishes a closed peer's pipe only once the socket's own thread has read the I/O
    // thread's commands, which a PUB does when it sends: while no broadcast goes out (waiting
    // for workers, serving), the connections that came and went would pile up.
    (void)sockets_.weights().get(zmq::sockopt::events);
    if (clock_.NowMs() >= next_heartbeat_ms_) {
      SendHeartbeats();
      DropSilentWorkers();
      if (metrics_) metrics_->Publish(StatusMessage());
      next_heartbeat_ms_ = clock_.NowMs() + c.heartbeat_interval_ms;
    }
    const bool training = stage_ != Stage::kServing && stop_reason.empty();
    if (training) loop_->Advance();
    if (auto rate = pool_eval_->Tick(registry_, training, clock_.WallS())) {
      session_.NoteEvalSuccess(*rate);  // in the next metrics.csv row
      session_.MaybeLog(/*force=*/!training);
    }
    loop_->StartDueCheck();  // a due check that waited for this one's result
    if (stage_ == Stage::kServing) continue;
    if (stop_reason.empty()) {
      stop_reason = session_.StopReason();
      if (stop_reason.empty()) continue;
      check_drain_deadline_s_ = clock_.WallS() + config_.eval.task_timeout_s;
    }
    // Training is over. The last periodic check lands first (it may choose best.pb), while
    // some worker lives to fly it and for no longer than a task may take.
    if (pool_eval_->checking() && registry_.live_count() > 0 &&
        clock_.WallS() < check_drain_deadline_s_)
      continue;
    if (auto rate = pool_eval_->TakeLocalResult(/*wait=*/true)) session_.NoteEvalSuccess(*rate);
    if (!config_.cluster.serve_after_training) break;
    // Every worker now takes evaluation jobs until a signal stops us.
    stage_ = Stage::kServing;
    (void)session_.SaveCheckpoint();  // a failure is logged and shown in the status
    session_.MaybeLog(/*force=*/true);
    spdlog::info("training stopped ({}); serving evaluation jobs until SIGTERM, checkpoint {}",
                 stop_reason, session_.last_checkpoint());
  }
  if (stop_reason.empty()) stop_reason = "signal";
  stage_ = Stage::kDone;
  const Status saved = session_.SaveCheckpoint();
  session_.MaybeLog(/*force=*/true);
  spdlog::info(
      "learner stopped ({}): {} env steps, {} iterations, {} episodes, {:.1f} s, "
      "mean return {:.2f}, success {:.1f}%, checkpoint {}",
      stop_reason, session_.env_steps(), session_.iterations(), session_.episodes(),
      session_.wall_s(), session_.window().mean_return(), 100.0 * session_.window().success_rate(),
      session_.last_checkpoint());
  // The final checkpoint is what a run leaves behind: without it the exit says so.
  return saved.ok() ? 0 : 1;
}

int LearnerServer::FailClosed() {
  // The ZAP handler admits nobody any more; close every socket so that no peer waits on us,
  // keep what was trained, and exit non-zero (learner_main returns this).
  spdlog::error(
      "security: the ZAP handler stopped ({}): refusing every new connection; the learner "
      "exits (exit code 3)",
      sockets_.security().failure());
  sockets_.Close();
  stage_ = Stage::kDone;
  (void)session_.SaveCheckpoint();  // a failure is logged; exit 3 stands either way
  return 3;
}

void LearnerServer::SendHeartbeats() {
  wire::Envelope envelope;
  envelope.mutable_heartbeat()->set_policy_version(session_.version());
  const std::string bytes = EncodeEnvelope(envelope);
  for (const auto& [id, w] : registry_.workers())
    if (w.alive) dispatcher_->SendTo(w.routing_id, bytes);
}

void LearnerServer::DropSilentWorkers() {
  const auto& c = config_.cluster;
  const int64_t timeout = int64_t{c.heartbeat_interval_ms} * c.heartbeat_liveness;
  for (uint32_t id : registry_.DropSilent(clock_.NowMs(), timeout, c.worker_start_timeout_ms)) {
    loop_->OnWorkerLost(id);
    pool_eval_->OnWorkerLost(id);
    spdlog::warn("worker {} dropped: silent for more than {} ms", id, timeout);
  }
}

Status LearnerServer::OnHello(const std::string& identity, const wire::Hello& hello,
                              const std::string& key) {
  const int envs = hello.envs() > 0 ? hello.envs() : config_.train.num_envs;
  auto joined = registry_.Hello(identity, hello, envs, key, clock_.NowMs(),
                                config_.cluster.min_hello_interval_ms);
  if (!joined.record) return Status::InvalidArgument(joined.refusal);
  // Barrier and scheduler forget a member this connection held; a peer that says hello
  // again keeps its record but starts a new session, so its task in flight goes to another.
  for (uint32_t id : joined.retired) {
    loop_->OnWorkerLost(id);
    pool_eval_->OnWorkerLost(id);
    spdlog::info("worker {} retired: its connection said hello as another peer", id);
  }
  WorkerRecord& w = *joined.record;
  if (joined.rejoined) {
    loop_->OnWorkerLost(w.id);
    pool_eval_->OnWorkerLost(w.id);
  }
  wire::Envelope envelope;
  auto* welcome = envelope.mutable_welcome();
  welcome->set_worker_id(w.id);
  welcome->set_config_yaml(ConfigToYaml(config_));
  welcome->set_weights_endpoint(endpoints_.weights);
  welcome->set_status_endpoint(endpoints_.status);
  welcome->set_env_offset(w.env_offset);
  welcome->set_envs(envs);
  *welcome->mutable_weights() = session_.weights();
  welcome->set_heartbeat_interval_ms(config_.cluster.heartbeat_interval_ms);
  welcome->set_heartbeat_liveness(config_.cluster.heartbeat_liveness);
  dispatcher_->SendTo(identity, EncodeEnvelope(envelope));
  // The host is the peer's own text: escaped, so a newline in it cannot forge a log line.
  spdlog::info("worker {} {}: {} pid {} role {} envs {} env offset {} at version {}{}{}", w.id,
               joined.rejoined ? fmt::format("said hello again ({} in all; record kept{})",
                                             w.hellos, w.lagging ? ", lagging" : "")
                               : std::string("joined"),
               EscapeForLog(w.host), w.pid, RoleName(w.role), envs, w.env_offset,
               session_.version(), key.empty() ? "" : " key ", key);
  return Status::Ok();
}

void LearnerServer::OnEvalJob(const std::string& identity, const wire::EvalJob& job) {
  pool_eval_->OnJobRequest(identity, job, session_.weights(), clock_.WallS());
}

RolloutShape LearnerServer::ExpectedRollout(const WorkerRecord& member) const {
  return loop_->ExpectedRollout(member);
}

void LearnerServer::OnRollout(WorkerRecord& member, wire::Rollout&& rollout) {
  loop_->OnRollout(member, std::move(rollout));
}

void LearnerServer::OnWeightsRequest(const std::string& identity) {
  dispatcher_->SendTo(identity, SharedMessage(loop_->weights_message()));
}

Status LearnerServer::OnTaskResult(WorkerRecord& member, const wire::TaskResult& result) {
  return pool_eval_->OnTaskResult(member, result);
}

void LearnerServer::HandleStatus() {
  zmq::socket_t& status = sockets_.status();
  for (int n = 0; n < kMaxStatusPerPoll; ++n) {
    zmq::message_t request;
    if (!status.recv(request, zmq::recv_flags::dontwait)) return;
    while (request.more()) (void)status.recv(request);  // REQ sends one frame; drain others
    status.send(zmq::buffer(StatusReply(request.to_string_view())), zmq::send_flags::dontwait);
  }
}

std::string LearnerServer::StatusReply(std::string_view request) const {
  if (request == "status") return StatusJson();
  return "{\"error\": \"unknown request; send the UTF-8 text status\"}";
}

std::string LearnerServer::StatusJson() const {
  return StatusReportJson(StatusMessage());
}

wire::StatusReport LearnerServer::StatusMessage() const {
  LearnerStatusInputs in;
  in.state = State();
  in.session = &session_;
  in.registry = &registry_;
  in.security = &sockets_.security();
  in.bad_messages = dispatcher_->bad_messages();
  in.bad_peers = &dispatcher_->bad_peers();
  in.eval_jobs_held = static_cast<uint32_t>(pool_eval_->client_jobs());
  in.eval_jobs_refused = pool_eval_->jobs_refused();
  in.steps_per_sec = loop_->steps_per_sec();
  in.iteration_us = &loop_->iteration_us();
  in.stragglers_preempted = loop_->stragglers_preempted();
  in.rows_per_iteration = loop_->rows_per_iteration();
  in.rollout_spread_us_p50 = loop_->rollout_spread().Quantile(0.50);
  in.rollout_spread_us_p99 = loop_->rollout_spread().Quantile(0.99);
  in.run_dir = run_dir_;
  in.uptime_s = clock_.WallS();
  in.now_ms = clock_.NowMs();
  return BuildStatusReport(in);
}

}  // namespace dronerl
