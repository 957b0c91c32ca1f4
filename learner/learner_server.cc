// LearnerServer: one poll loop over the control and status sockets; updates when the barrier
// completes or times out; heartbeats and silence checks on a fixed interval.
#include "learner/learner_server.h"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/base/build_info.h"
#include "common/base/json.h"
#include "common/base/resident_memory.h"
#include "common/net/zmq_sockets.h"
#include "common/rl/checkpoint.h"
#include "learner/barrier_lag.h"

namespace dronerl {

const char* LearnerStateName(LearnerState state) {
  switch (state) {
    case LearnerState::kWaitingForWorkers:
      return "waiting_for_workers";
    case LearnerState::kTraining:
      return "training";
    case LearnerState::kServing:
      return "serving";
    case LearnerState::kDone:
      return "done";
  }
  return "unknown";
}
namespace {

const char* RoleName(wire::Role role) {
  switch (role) {
    case wire::ROLE_TRAIN:
      return "train";
    case wire::ROLE_EVAL:
      return "eval";
    default:
      return "any";
  }
}

std::string PeerName(const std::string& routing_id) {
  static const char* hex = "0123456789abcdef";
  std::string name;
  for (unsigned char c : routing_id) {
    name += hex[c >> 4];
    name += hex[c & 15];
  }
  return name;
}

constexpr size_t kMaxLoggedPeers = 1024;
constexpr int kMaxMessagesPerPoll = 256;  // status requests get a turn even under a flood
constexpr auto kMaxControlTurn = std::chrono::milliseconds(20);  // ... and of big messages

}  // namespace

LearnerServer::LearnerServer(const Config& config, const std::string& run_dir, bool resume)
    : config_(config),
      session_(config, run_dir, resume),
      run_dir_(session_.run_dir().string()),
      context_(2),  // two I/O threads: status answers never queue behind a big message
      security_(context_, config.security, config.cluster.bind_host),
      start_(std::chrono::steady_clock::now()) {
  const auto& c = config_.cluster;
  limits_.max_message_bytes = static_cast<size_t>(c.max_message_mb) << 20;
  // Bounds from this run's own config: a peer's rollout can hold no more steps, observations
  // or parameters than a real one, checked before anything is parsed (wire_bounds.h).
  limits_.max_n_steps = config_.a2c.n_steps;
  limits_.max_obs_size = session_.obs_size();
  limits_.max_policy_params =
      static_cast<int64_t>(ActorCritic::ParamCount(session_.learner().net().shape()));
  limits_.max_abs_observation = config_.a2c.max_abs_observation;
  limits_.allow_learner_bodies = false;
  SocketSettings settings;
  settings.linger_ms = 0;
  settings.send_timeout_ms = 100;
  settings.heartbeat_interval_ms = c.heartbeat_interval_ms;
  // The socket's ceiling is twice the message limit: between the two a message is received,
  // counted and dropped; beyond it libzmq drops the sender's connection before buffering.
  settings.max_message_bytes = 2 * static_cast<int64_t>(limits_.max_message_bytes);
  settings.receive_hwm = 100;
  settings.kernel_buffer_bytes = 4 << 20;  // a weights broadcast in one go (zmq_sockets.h)
  control_ = MakeSocket(context_, zmq::socket_type::router, SocketSide::kServer, settings);
  weights_ = MakeSocket(context_, zmq::socket_type::pub, SocketSide::kServer, settings);
  settings.max_message_bytes = 4096;  // status requests are one word
  settings.kernel_buffer_bytes = 0;
  status_ = MakeSocket(context_, zmq::socket_type::rep, SocketSide::kServer, settings);
  security_.Secure(control_, LearnerSocket::kControl);
  security_.Secure(weights_, LearnerSocket::kWeights);
  security_.Secure(status_, LearnerSocket::kStatus);
  // Status on I/O thread 2, the peers' traffic on thread 1: while thread 1 reads a 60 MB
  // message from a peer, status still answers within milliseconds.
  control_.set(zmq::sockopt::affinity, uint64_t{1});
  weights_.set(zmq::sockopt::affinity, uint64_t{1});
  status_.set(zmq::sockopt::affinity, uint64_t{2});
  endpoints_.control = BindTcp(control_, c.bind_host, c.control_port);
  endpoints_.weights = BindTcp(weights_, c.bind_host, c.weights_port);
  endpoints_.status = BindTcp(status_, security_.StatusBindHost(c.bind_host), c.status_port);
  if (c.metrics_port >= 0) {
    const std::string host = !c.metrics_bind_host.empty() ? c.metrics_bind_host
                             : config_.security.enabled   ? "127.0.0.1"
                                                          : c.bind_host;
    if (host != "127.0.0.1" && host != "localhost")
      spdlog::warn("metrics on {}: plain HTTP, readable by anyone who reaches that address", host);
    metrics_ = std::make_unique<MetricsServer>(host, c.metrics_port);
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

  EncodeWeights();
  barrier_ = RolloutBarrier(session_.version());
  pool_eval_ = std::make_unique<PoolEvaluation>(
      config_, [this](const std::string& id, wire::Envelope& e) { SendTo(id, e); });
}

LearnerServer::~LearnerServer() = default;

int64_t LearnerServer::NowUs() const {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() -
                                                               start_)
      .count();
}

int64_t LearnerServer::NowMs() const {
  return NowUs() / 1000;
}

double LearnerServer::WallS() const {
  return static_cast<double>(NowMs()) / 1000.0;
}

int LearnerServer::Run(const std::atomic<bool>& stop) {
  const auto& c = config_.cluster;
  zmq::pollitem_t items[] = {{control_.handle(), 0, ZMQ_POLLIN, 0},
                             {status_.handle(), 0, ZMQ_POLLIN, 0}};
  std::string stop_reason;
  while (!stop.load()) {
    if (security_.failed()) return FailClosed();
    Poll(items, 2, std::chrono::milliseconds(std::min(c.heartbeat_interval_ms, 50)));
    if (items[0].revents & ZMQ_POLLIN) HandleControl();
    if (items[1].revents & ZMQ_POLLIN) HandleStatus();
    if (NowMs() >= next_heartbeat_ms_) {
      SendHeartbeats();
      DropSilentWorkers();
      if (metrics_) metrics_->Publish(StatusMessage());
      next_heartbeat_ms_ = NowMs() + c.heartbeat_interval_ms;
    }
    const bool training = state_ != LearnerState::kServing && stop_reason.empty();
    if (training) AdvanceBarrier();
    if (auto rate = pool_eval_->Tick(registry_, training, WallS())) {
      session_.NoteEvalSuccess(*rate);  // in the next metrics.csv row
      session_.MaybeLog(/*force=*/!training);
    }
    StartDueCheck();  // a due check that waited for this one's result
    if (state_ == LearnerState::kServing) continue;
    if (stop_reason.empty()) {
      stop_reason = session_.StopReason();
      if (stop_reason.empty()) continue;
      check_drain_deadline_s_ = WallS() + config_.eval.task_timeout_s;
    }
    // Training is over. The last periodic check lands first (it may choose best.pb), while
    // some worker lives to fly it and for no longer than a task may take.
    if (pool_eval_->checking() && registry_.live_count() > 0 && WallS() < check_drain_deadline_s_)
      continue;
    if (auto rate = pool_eval_->TakeLocalResult(/*wait=*/true)) session_.NoteEvalSuccess(*rate);
    if (!config_.cluster.serve_after_training) break;
    // Every worker now takes evaluation jobs until a signal stops us.
    state_ = LearnerState::kServing;
    (void)session_.SaveCheckpoint();  // a failure is logged and shown in the status
    session_.MaybeLog(/*force=*/true);
    spdlog::info("training stopped ({}); serving evaluation jobs until SIGTERM, checkpoint {}",
                 stop_reason, session_.last_checkpoint());
  }
  if (stop_reason.empty()) stop_reason = "signal";
  state_ = LearnerState::kDone;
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
      security_.failure());
  control_.close();
  weights_.close();
  status_.close();
  state_ = LearnerState::kDone;
  (void)session_.SaveCheckpoint();  // a failure is logged; exit 3 stands either way
  return 3;
}

void LearnerServer::HandleControl() {
  const auto turn_end = std::chrono::steady_clock::now() + kMaxControlTurn;
  for (int n = 0; n < kMaxMessagesPerPoll && std::chrono::steady_clock::now() < turn_end; ++n) {
    const ReceiveStatus received = ReceiveMessage(control_, limits_.max_message_bytes, 3, &frames_);
    if (received == ReceiveStatus::kNothing) return;
    if (received != ReceiveStatus::kOk) {
      CountBadMessage("", received == ReceiveStatus::kTooLarge
                              ? "message larger than cluster.max_message_mb"
                              : "message with more than one frame");
      continue;
    }
    const std::string routing_id = frames_[0].to_string();
    if (frames_.size() == 3 && frames_[1].size() == 0) {
      // A REQ client (dronerl status --learner CONTROL): [id][empty][request].
      const std::string reply = StatusReply(frames_[2].to_string_view());
      control_.send(zmq::buffer(routing_id), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
      control_.send(zmq::message_t(), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
      control_.send(zmq::buffer(reply), zmq::send_flags::dontwait);
      continue;
    }
    if (frames_.size() != 2) {
      CountBadMessage(routing_id, "message without a payload frame");
      continue;
    }
    wire::Envelope envelope;
    const Status status = DecodeEnvelope(frames_[1].data(), frames_[1].size(), limits_, &envelope);
    if (!status.ok()) {
      if (WorkerRecord* w = registry_.FindLive(routing_id)) registry_.Heard(*w, NowMs());
      CountBadMessage(routing_id, status.message());
      continue;
    }
    // With CURVE, libzmq attached the sender's authenticated key; a rollout counts for the
    // key that joined on this connection, never for an id a message claims.
    const std::string key = AuthenticatedKey(frames_[1]);
    if (envelope.has_hello()) {
      if (!security_.MayTrain(frames_[1])) {
        CountBadMessage(routing_id,
                        "hello from a client key (security.client_keys_file): "
                        "clients may ask for status and send evaluation jobs, never train");
        continue;
      }
      OnHello(routing_id, envelope.hello(), key);
      continue;
    }
    if (envelope.has_eval_job()) {  // a client (dronerl eval --learner), not a worker
      pool_eval_->OnJobRequest(routing_id, envelope.eval_job(), session_.weights(), WallS());
      continue;
    }
    WorkerRecord* worker = registry_.FindLive(routing_id);
    if (worker && worker->key != key) {
      CountBadMessage(routing_id, "message from a key other than the one that said hello");
      continue;
    }
    if (!worker) {
      wire::Envelope reject;
      reject.mutable_reject()->set_reason("unknown worker: say hello");
      SendTo(routing_id, reject);
      continue;
    }
    registry_.Heard(*worker, NowMs());
    worker->ready = true;  // it speaks after its welcome, so its envs are built
    switch (envelope.body_case()) {
      case wire::Envelope::kHeartbeat:
        worker->rss_kb = static_cast<int64_t>(
            std::min<uint64_t>(envelope.heartbeat().rss_kb(), uint64_t{1} << 40));
        break;
      case wire::Envelope::kWeightsRequest:
        SendWeightsTo(routing_id);
        break;
      case wire::Envelope::kRollout:
        OnRollout(*worker, envelope.rollout());
        break;
      case wire::Envelope::kTaskResult: {
        const Status s = pool_eval_->OnTaskResult(worker->id, envelope.task_result());
        if (!s.ok()) CountBadMessage(routing_id, s.message());
        break;
      }
      default:
        CountBadMessage(routing_id, "a message only the learner sends");
        break;
    }
  }
}

void LearnerServer::OnHello(const std::string& routing_id, const wire::Hello& hello,
                            const std::string& key) {
  const int envs = hello.envs() > 0 ? hello.envs() : config_.train.num_envs;
  WorkerRecord& w = registry_.Join(routing_id, hello, envs, NowMs());
  w.key = key;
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
  SendTo(routing_id, envelope);
  spdlog::info("worker {} joined: {} pid {} role {} envs {} env offset {} at version {}{}{}", w.id,
               w.host, w.pid, RoleName(w.role), envs, w.env_offset, session_.version(),
               key.empty() ? "" : " key ", key);
}

void LearnerServer::OnRollout(WorkerRecord& worker, const wire::Rollout& rollout) {
  RolloutShape shape;
  shape.num_envs = worker.envs;
  shape.n_steps = config_.a2c.n_steps;
  shape.obs_size = session_.obs_size();
  shape.action_count = session_.action_count();
  const Status status = CheckRollout(rollout, limits_, shape);
  if (!status.ok()) {
    CountBadMessage(worker.routing_id, status.message());
    return;
  }
  const double collect_us = 1e6 * rollout.collect_seconds();
  RolloutFromWire(rollout, &decoded_);
  const int64_t steps = decoded_.env_steps();
  const auto result = barrier_.Offer(worker.id, std::move(decoded_));
  if (result == RolloutBarrier::OfferResult::kAccepted) {
    if (NoteDelivered(worker))
      spdlog::info("worker {} re-enters the barrier (rollout of version {} accepted)", worker.id,
                   rollout.policy_version());
    worker.env_steps += steps;
    split_sums_.collect += collect_us;
    ++split_sums_.rollouts;
  } else {
    ++worker.rollouts_dropped;
    spdlog::debug("worker {}: rollout of version {} dropped (barrier waits for {})", worker.id,
                  rollout.policy_version(), barrier_.version());
  }
}

void LearnerServer::SendTo(const std::string& routing_id, wire::Envelope& envelope) {
  const std::string bytes = EncodeEnvelope(envelope);
  // ROUTER never blocks: a message to a gone or full peer is dropped, which heartbeats cover.
  control_.send(zmq::buffer(routing_id), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  control_.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
}

void LearnerServer::SendWeightsTo(const std::string& routing_id) {
  control_.send(zmq::buffer(routing_id), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  control_.send(SharedMessage(weights_message_), zmq::send_flags::dontwait);
}

void LearnerServer::EncodeWeights() {
  weights_message_ =
      std::make_shared<const std::string>(EncodeEnvelope(session_.weights_envelope()));
}

void LearnerServer::PublishWeights() {
  EncodeWeights();
  weights_.send(SharedMessage(weights_message_), zmq::send_flags::dontwait);
}

void LearnerServer::SendHeartbeats() {
  wire::Envelope envelope;
  envelope.mutable_heartbeat()->set_policy_version(session_.version());
  const std::string bytes = EncodeEnvelope(envelope);
  for (const auto& [id, w] : registry_.workers()) {
    if (!w.alive) continue;
    control_.send(zmq::buffer(w.routing_id), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    control_.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }
}

void LearnerServer::DropSilentWorkers() {
  const auto& c = config_.cluster;
  const int64_t timeout = int64_t{c.heartbeat_interval_ms} * c.heartbeat_liveness;
  for (uint32_t id : registry_.DropSilent(NowMs(), timeout, c.worker_start_timeout_ms)) {
    barrier_.Drop(id);
    pool_eval_->OnWorkerLost(id);
    spdlog::warn("worker {} dropped: silent for more than {} ms", id, timeout);
  }
}

void LearnerServer::AdvanceBarrier() {
  const int64_t now = NowMs();
  const uint64_t version = session_.version();
  if (pool_eval_->pauses_training()) {  // a check is due while the previous one still flies:
    if (barrier_.is_open()) {           // hold the rollouts, but start the clock afterwards
      barrier_.Open(version, registry_.LiveTrainerIds(), now);
      barrier_opened_us_ = NowUs();
    }
    return;
  }
  if (!barrier_.is_open()) {
    // Before this process's first update, wait for min_workers so that a fixed set of
    // workers shapes every batch from the start (reproducible runs, no lone first worker).
    const size_t needed = updated_ ? 1 : static_cast<size_t>(config_.cluster.min_workers);
    if (registry_.LiveTrainerIds().size() >= needed) {
      barrier_.Open(version, BarrierMembers(registry_), now);
      barrier_opened_us_ = NowUs();
      state_ = LearnerState::kTraining;
    } else {
      state_ = LearnerState::kWaitingForWorkers;
    }
    return;
  }
  const bool timed_out = barrier_.TimedOut(now, config_.cluster.barrier_timeout_ms);
  if (!barrier_.complete() && !timed_out) return;
  if (barrier_.received() == 0) {  // everyone it waited for died or stayed silent: wait anew
    barrier_.Close();
    return;
  }
  for (uint32_t id : barrier_.pending()) {
    spdlog::warn("worker {}: no rollout of version {} within {} ms", id, version,
                 config_.cluster.barrier_timeout_ms);
  }
  for (uint32_t id :
       NoteMissedBarrier(registry_, barrier_.pending(), config_.cluster.max_missed_barriers))
    spdlog::warn(
        "worker {} lagging: {} barriers in a row without an accepted rollout; the "
        "barrier no longer waits for it",
        id, config_.cluster.max_missed_barriers);
  const int64_t complete_us = NowUs();
  const std::vector<Rollout> batch = barrier_.Take();
  session_.Update(batch);
  updated_ = true;
  const int64_t updated_us = NowUs();
  PublishWeights();
  const int64_t published_us = NowUs();
  split_sums_.waiting += static_cast<double>(complete_us - barrier_opened_us_);
  split_sums_.update += static_cast<double>(updated_us - complete_us);
  split_sums_.publish += static_cast<double>(published_us - updated_us);
  ++split_sums_.iterations;
  const double wall = WallS();
  if (wall - rate_window_start_s_ >= 1.0) {
    steps_per_sec_ = static_cast<double>(session_.env_steps() - rate_window_steps_) /
                     (wall - rate_window_start_s_);
    rate_window_start_s_ = wall;
    rate_window_steps_ = session_.env_steps();
    const double n = static_cast<double>(split_sums_.iterations);
    split_means_.set_waiting(split_sums_.waiting / n);
    split_means_.set_update(split_sums_.update / n);
    split_means_.set_publish(split_sums_.publish / n);
    split_means_.set_collect(split_sums_.rollouts > 0
                                 ? split_sums_.collect / static_cast<double>(split_sums_.rollouts)
                                 : 0.0);
    split_sums_ = {};
  }
  pool_eval_->OnIteration(session_.iterations());
  StartDueCheck();
  session_.MaybeLog();
  const auto members = BarrierMembers(registry_);
  if (!members.empty()) {
    barrier_.Open(session_.version(), members, now);
    barrier_opened_us_ = NowUs();
  }
}

void LearnerServer::StartDueCheck() {
  if (pool_eval_->StartIfDue(session_.weights(), registry_, WallS()))
    session_.HoldBestCandidate();  // no update since the check fell due: these are its weights
}

void LearnerServer::HandleStatus() {
  for (int n = 0; n < kMaxMessagesPerPoll; ++n) {
    zmq::message_t request;
    if (!status_.recv(request, zmq::recv_flags::dontwait)) return;
    while (request.more()) (void)status_.recv(request);  // REQ sends one frame; drain others
    status_.send(zmq::buffer(StatusReply(request.to_string_view())), zmq::send_flags::dontwait);
  }
}

std::string LearnerServer::StatusReply(std::string_view request) const {
  if (request == "status") return StatusJson();
  return "{\"error\": \"unknown request; send the UTF-8 text status\"}";
}

std::string LearnerServer::StatusJson() const {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(StatusMessage(), &json, options);
  return json;
}

wire::StatusReport LearnerServer::StatusMessage() const {
  wire::StatusReport report;
  report.set_state(LearnerStateName(state_));
  report.set_build(std::string(BuildLine()));
  report.set_iteration(static_cast<uint32_t>(session_.iterations()));
  report.set_policy_version(static_cast<uint32_t>(session_.version()));
  report.set_env_steps(static_cast<double>(session_.env_steps()));
  report.set_steps_per_sec(steps_per_sec_);
  report.set_episodes(static_cast<double>(session_.episodes()));
  report.set_success_rate(session_.window().success_rate());
  report.set_mean_return(session_.window().mean_return());
  report.set_last_checkpoint(session_.last_checkpoint());
  report.set_last_checkpoint_error(session_.last_checkpoint_error());
  report.set_last_metrics_error(session_.last_metrics_error());
  report.set_bad_messages(bad_messages_);
  report.set_skipped_updates(static_cast<double>(session_.skipped_updates()));
  report.set_run_dir(run_dir_);
  report.set_uptime_s(WallS());
  *report.mutable_iteration_us() = split_means_;
  report.set_rss_mib(static_cast<double>(SelfResidentKb()) / 1024.0);
  const int64_t now = NowMs();
  uint32_t alive = 0;
  for (const auto& [id, w] : registry_.workers()) {
    auto* s = report.add_workers();
    s->set_id(id);
    s->set_host(w.host);
    s->set_role(RoleName(w.role));
    s->set_alive(w.alive);
    s->set_last_heartbeat_ms(static_cast<double>(now - w.last_heard_ms));
    s->set_env_steps(static_cast<double>(w.env_steps));
    s->set_rollouts_dropped(w.rollouts_dropped);
    s->set_envs(w.envs);
    s->set_pid(w.pid);
    s->set_key(w.key);
    s->set_lagging(w.lagging);
    s->set_missed_barriers(w.missed_barriers);
    s->set_barriers_missed(w.barriers_missed_total);
    s->set_rss_mib(static_cast<double>(w.rss_kb) / 1024.0);
    alive += w.alive;
  }
  report.set_workers_alive(alive);
  const auto counts = security_.counts();
  auto* security = report.mutable_security();
  security->set_enabled(security_.enabled());
  security->set_allowed_keys(static_cast<uint32_t>(security_.allowed_key_count()));
  security->set_client_keys(static_cast<uint32_t>(security_.client_key_count()));
  security->set_admitted(static_cast<double>(counts.admitted));
  security->set_refused(static_cast<double>(counts.refused()));
  security->set_refused_key(static_cast<double>(counts.refused_key));
  security->set_refused_handshake(static_cast<double>(counts.refused_handshake));
  security->set_status_access(security_.status_access());
  return report;
}

void LearnerServer::CountBadMessage(const std::string& peer, const std::string& problem) {
  ++bad_messages_;
  if (logged_peers_.size() >= kMaxLoggedPeers) logged_peers_.clear();
  if (!logged_peers_.insert(peer).second) return;
  spdlog::warn("bad message from peer {} dropped ({} so far; logged once per peer): {}",
               peer.empty() ? "(unknown)" : PeerName(peer), bad_messages_, problem);
}

}  // namespace dronerl
