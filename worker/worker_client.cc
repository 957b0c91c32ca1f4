// WorkerClient: the Lazy Pirate style join (time-out, new socket, back-off) and the rollout
// loop with heartbeats both ways; control messages read during a rollout (to see a Preempt)
// wait in a queue for the loop.
#include "worker/worker_client.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <thread>

#include "common/base/resident_memory.h"
#include "common/net/socket_security.h"
#include "common/net/zmq_sockets.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

// "tcp://HOST:PORT" -> HOST and PORT; empty strings when it has no port.
std::pair<std::string, std::string> SplitEndpoint(const std::string& endpoint) {
  const auto scheme = endpoint.find("://");
  const auto colon = endpoint.rfind(':');
  if (scheme == std::string::npos || colon == std::string::npos || colon <= scheme + 3)
    return {"", ""};
  return {endpoint.substr(scheme + 3, colon - scheme - 3), endpoint.substr(colon + 1)};
}

std::string Hostname() {
  char name[256] = {};
  gethostname(name, sizeof(name) - 1);
  return name;
}

}  // namespace

WorkerClient::WorkerClient(WorkerOptions options) : options_(std::move(options)), context_(1) {
  learner_host_ = SplitEndpoint(options_.learner).first;
  if (learner_host_.empty() || options_.learner.rfind("tcp://", 0) != 0)
    throw std::invalid_argument("--learner must look like tcp://HOST:PORT, got '" +
                                options_.learner + "'");
}

WorkerClient::~WorkerClient() = default;

int64_t WorkerClient::NowMs() const {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                               start_)
      .count();
}

int WorkerClient::Run(const std::atomic<bool>& stop) {
  int backoff_ms = options_.backoff_initial_ms;
  while (!stop.load()) {
    if (Join(stop)) {
      backoff_ms = options_.backoff_initial_ms;
      const SessionEnd end = Serve(stop);
      if (end == SessionEnd::kStopped) break;
      if (end == SessionEnd::kRejected) continue;  // the learner forgot us: hello at once
      spdlog::warn("worker {}: learner silent, reconnecting", worker_id_);
    }
    control_.reset();
    weights_.reset();
    for (int waited = 0; waited < backoff_ms && !stop.load(); waited += 20)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    backoff_ms = std::min(2 * backoff_ms, options_.backoff_max_ms);
  }
  return 0;
}

bool WorkerClient::Join(const std::atomic<bool>& stop) {
  SocketSettings settings;
  settings.linger_ms = 0;
  settings.send_timeout_ms = 1000;
  settings.kernel_buffer_bytes = 4 << 20;  // a weights broadcast in one go (zmq_sockets.h)
  settings.max_message_bytes = 2 * static_cast<int64_t>(limits_.max_message_bytes);
  control_.reset();
  weights_.reset();
  deferred_.clear();
  control_.emplace(MakeSocket(context_, zmq::socket_type::dealer, SocketSide::kClient, settings));
  control_->connect(options_.learner);
  wire::Envelope envelope;
  auto* hello = envelope.mutable_hello();
  hello->set_host(Hostname());
  hello->set_pid(getpid());
  hello->set_role(options_.role);
  hello->set_envs(options_.envs);
  hello->add_capabilities("policy");
  hello->add_capabilities("astar");
  Send(envelope);

  const int64_t deadline = NowMs() + options_.hello_timeout_ms;
  std::vector<zmq::message_t> frames;
  while (!stop.load() && NowMs() < deadline) {
    zmq::pollitem_t item{control_->handle(), 0, ZMQ_POLLIN, 0};
    Poll(&item, 1, std::chrono::milliseconds(50));
    if (ReceiveMessage(*control_, limits_.max_message_bytes, 1, &frames) != ReceiveStatus::kOk)
      continue;
    wire::Envelope reply;
    const Status status = DecodeEnvelope(frames[0].data(), frames[0].size(), limits_, &reply);
    if (!status.ok()) {
      spdlog::warn("bad message from the learner dropped: {}", status.message());
      continue;
    }
    if (!reply.has_welcome()) continue;  // a heartbeat meant for a previous session
    ApplyWelcome(reply.welcome());
    settings.max_message_bytes = -1;
    weights_.emplace(MakeSocket(context_, zmq::socket_type::sub, SocketSide::kClient, settings));
    // A relay is a CURVE server of its own key: the hook made this socket the learner's client.
    if (options_.weights_keys.enabled()) SecureClientSocket(*weights_, options_.weights_keys);
    weights_->set(zmq::sockopt::subscribe, "");
    weights_->connect(weights_endpoint_);
    return true;
  }
  return false;
}

void WorkerClient::ApplyWelcome(const wire::Welcome& welcome) {
  worker_id_ = welcome.worker_id();
  const bool same_setup = collector_ && welcome.config_yaml() == config_yaml_ &&
                          welcome.env_offset() == env_offset_ && welcome.envs() == envs_;
  config_yaml_ = welcome.config_yaml();
  config_ = ParseConfig(config_yaml_, "the learner's welcome");
  limits_.max_message_bytes = static_cast<size_t>(config_.cluster.max_message_mb) << 20;
  env_offset_ = welcome.env_offset();
  envs_ = welcome.envs();
  heartbeat_interval_ms_ = welcome.heartbeat_interval_ms();
  heartbeat_liveness_ = welcome.heartbeat_liveness();
  const auto [host, port] = SplitEndpoint(welcome.weights_endpoint());
  // The learner binds every socket on one host; reach them the way the control one was.
  weights_endpoint_ = options_.weights_endpoint.empty() ? "tcp://" + learner_host_ + ":" + port
                                                        : options_.weights_endpoint;
  if (!same_setup) {
    std::vector<std::unique_ptr<Env>> envs;
    envs.reserve(static_cast<size_t>(envs_));
    for (int e = 0; e < envs_; ++e) envs.push_back(MakeEnv(config_.env));
    collector_ = std::make_unique<RolloutCollector>(std::move(envs), config_.a2c.n_steps,
                                                    CollectorSeed(config_.train.seed), env_offset_);
    // The emulated simulator's wait per decision step, seeded by this worker's env offset
    // and scaled for this worker alone (--sim-latency-scale: a slower host).
    EnvOptions latency_env = config_.env;
    latency_env.sim_latency_ms *= options_.sim_latency_scale;
    collector_->SetSimulatorLatency(
        MakeSimulatorLatency(latency_env, config_.train.seed, env_offset_));
  }
  // One thread per worker: the pool's parallelism for evaluation is its workers.
  if (!same_setup || !tasks_) tasks_ = std::make_unique<TaskRunner>(config_, /*threads=*/1);
  policy_.reset();
  last_rolled_version_.reset();
  preempted_version_.reset();
  AdoptWeights(welcome.weights());
  spdlog::info("worker {}: joined the learner at {} ({} envs from global env {}, version {})",
               worker_id_, options_.learner, envs_, env_offset_, learner_version_);
}

void WorkerClient::AdoptWeights(const wire::Weights& weights) {
  learner_version_ = std::max(learner_version_, weights.version());
  if (policy_ && weights.version() <= policy_->version) return;
  // Decode into the spare snapshot (its buffers are reused) and swap it in.
  if (!spare_policy_) spare_policy_ = std::make_unique<PolicySnapshot>();
  const NetworkShape* expected = policy_ ? &policy_->net.shape() : nullptr;
  if (const Status s = FromProto(weights.policy(), spare_policy_.get(), expected); !s.ok()) {
    spdlog::warn("worker {}: weights version {} refused: {}", worker_id_, weights.version(),
                 s.message());
    return;
  }
  spare_policy_->version = weights.version();
  std::swap(policy_, spare_policy_);
}

WorkerClient::SessionEnd WorkerClient::Serve(const std::atomic<bool>& stop) {
  const bool trains = options_.role != wire::ROLE_EVAL;
  int64_t last_heard_ms = NowMs();
  int64_t next_heartbeat_ms = 0;
  int64_t next_request_ms = 0;
  std::vector<zmq::message_t> frames;
  zmq::pollitem_t items[] = {{control_->handle(), 0, ZMQ_POLLIN, 0},
                             {weights_->handle(), 0, ZMQ_POLLIN, 0}};
  while (!stop.load()) {
    const bool ready =
        trains && policy_ && (!last_rolled_version_ || policy_->version > *last_rolled_version_);
    Poll(items, 2, std::chrono::milliseconds(ready ? 0 : 20));
    // Weights broadcasts: decode each, keep the newest.
    while (ReceiveMessage(*weights_, limits_.max_message_bytes, 1, &frames) == ReceiveStatus::kOk) {
      wire::Envelope message;
      if (DecodeEnvelope(frames[0].data(), frames[0].size(), limits_, &message).ok() &&
          message.has_weights())
        AdoptWeights(message.weights());
    }
    ReadControl();
    while (!deferred_.empty()) {
      wire::Envelope message = std::move(deferred_.front());
      deferred_.pop_front();
      last_heard_ms = NowMs();
      if (!HandleControl(message)) return SessionEnd::kRejected;
    }
    if (auto result = tasks_->TakeResult()) {
      wire::Envelope envelope;
      *envelope.mutable_task_result() = std::move(*result);
      Send(envelope);
    }
    const int64_t now = NowMs();
    if (now - last_heard_ms > int64_t{heartbeat_interval_ms_} * heartbeat_liveness_)
      return SessionEnd::kLearnerLost;
    if (now >= next_heartbeat_ms) {
      wire::Envelope heartbeat;
      heartbeat.mutable_heartbeat()->set_policy_version(policy_ ? policy_->version : 0);
      heartbeat.mutable_heartbeat()->set_rss_kb(static_cast<uint64_t>(
          std::max<int64_t>(0, SelfResidentKb())));  // the learner's status shows it
      Send(heartbeat);
      next_heartbeat_ms = now + heartbeat_interval_ms_;
    }
    if (!trains) continue;
    if (policy_ && (!last_rolled_version_ || policy_->version > *last_rolled_version_)) {
      CollectAndSend();
    } else if ((!policy_ || learner_version_ > policy_->version) && now >= next_request_ms) {
      // A missed broadcast (PUB drops for slow joiners): ask on the control socket.
      wire::Envelope request;
      request.mutable_weights_request()->set_have_version(policy_ ? policy_->version : 0);
      Send(request);
      next_request_ms = now + heartbeat_interval_ms_;
    }
  }
  return SessionEnd::kStopped;
}

void WorkerClient::ReadControl() {
  ReceiveStatus received;
  while ((received = ReceiveMessage(*control_, limits_.max_message_bytes, 1, &control_frames_)) !=
         ReceiveStatus::kNothing) {
    if (received != ReceiveStatus::kOk) continue;
    wire::Envelope message;
    const Status status =
        DecodeEnvelope(control_frames_[0].data(), control_frames_[0].size(), limits_, &message);
    if (!status.ok()) {
      spdlog::warn("worker {}: bad message from the learner dropped: {}", worker_id_,
                   status.message());
      continue;
    }
    if (message.has_preempt())
      preempted_version_ =
          std::max(preempted_version_.value_or(0), message.preempt().policy_version());
    deferred_.push_back(std::move(message));
  }
}

bool WorkerClient::HandleControl(const wire::Envelope& message) {
  if (message.has_reject()) {
    spdlog::info("worker {}: learner says '{}'", worker_id_, message.reject().reason());
    return false;
  }
  if (message.has_heartbeat())
    learner_version_ = std::max(learner_version_, message.heartbeat().policy_version());
  if (message.has_weights()) AdoptWeights(message.weights());
  if (message.has_task() && !tasks_->Start(message.task())) {
    // Say so at once: the learner hands the task to another worker instead of waiting
    // for its deadline.
    spdlog::warn("worker {}: task {} refused, a task is still running", worker_id_,
                 message.task().task_id());
    wire::Envelope refusal;
    refusal.mutable_task_result()->set_job_id(message.task().job_id());
    refusal.mutable_task_result()->set_task_id(message.task().task_id());
    refusal.mutable_task_result()->set_error("refused: this worker is still running a task");
    Send(refusal);
  }
  return true;
}

void WorkerClient::CollectAndSend() {
  const auto begin = std::chrono::steady_clock::now();
  const uint64_t version = policy_->version;
  // Preemption (cluster.sync_fraction < 1): one non-blocking read of the control socket per
  // decision step; at 1.0 the socket is not touched during a rollout.
  EarlyStop early_stop;
  early_stop.min_steps = config_.cluster.MinRolloutSteps(config_.a2c.n_steps);
  early_stop.requested = [this, version] {
    ReadControl();
    return preempted_version_ == version;
  };
  collector_->Collect(policy_->net, policy_->norm, version, &rollout_,
                      config_.cluster.preempts() ? &early_stop : nullptr);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  auto* wire_rollout = rollout_envelope_.mutable_rollout();
  RolloutToWire(rollout_, wire_rollout);
  wire_rollout->set_collect_seconds(seconds);
  Send(rollout_envelope_);
  last_rolled_version_ = policy_->version;
  ++rollouts_sent_;
}

void WorkerClient::Send(wire::Envelope& envelope) {
  const std::string bytes = EncodeEnvelope(envelope);
  // A full queue (learner gone) makes this fail after the send time-out; heartbeats decide.
  (void)SendFrame(*control_, zmq::buffer(bytes), zmq::send_flags::none);
}

}  // namespace dronerl
