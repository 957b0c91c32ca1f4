// WirePeer: one DEALER socket and a poll loop per peer (bench/wire_peers.h).
#include "bench/wire_peers.h"

#include <unistd.h>

#include <chrono>
#include <optional>
#include <zmq.hpp>

#include "common/rl/rollout.h"
#include "common/wire/wire.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

std::string Encode(wire::Envelope& envelope) {
  return EncodeEnvelope(envelope);
}

// A rollout of the declared shape (every field consistent), tagged `version`.
wire::Envelope ValidRollout(int envs, int n_steps, int obs_size, uint64_t version) {
  Rollout r;
  r.policy_version = version;
  r.num_envs = envs;
  r.n_steps = n_steps;
  r.obs_size = obs_size;
  const size_t steps = static_cast<size_t>(envs) * n_steps;
  r.obs.assign(steps * obs_size, 0.5f);
  r.actions.assign(steps, 1);
  r.rewards.assign(steps, 0.1f);
  r.terminated.assign(steps, 0);
  r.truncated.assign(steps, 0);
  r.last_obs.assign(static_cast<size_t>(envs) * obs_size, 0.5f);
  wire::Envelope envelope;
  RolloutToWire(r, envelope.mutable_rollout());
  return envelope;
}

}  // namespace

WirePeer::WirePeer(std::string control, PeerMode mode, int envs, int n_steps, int obs_size,
                   int heartbeat_interval_ms, int rehello_ms, bool reconnect)
    : control_(std::move(control)),
      mode_(mode),
      envs_(envs),
      n_steps_(n_steps),
      obs_size_(obs_size),
      heartbeat_interval_ms_(heartbeat_interval_ms),
      rehello_ms_(rehello_ms),
      reconnect_(reconnect) {
  thread_ = std::thread([this] { Loop(); });
}

WirePeer::~WirePeer() {
  Stop();
}

void WirePeer::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void WirePeer::Loop() {
  zmq::context_t context(1);
  std::optional<zmq::socket_t> socket;
  auto connect = [&] {
    socket.emplace(context, zmq::socket_type::dealer);
    socket->set(zmq::sockopt::linger, 0);
    socket->set(zmq::sockopt::sndtimeo, 200);
    socket->connect(control_);
  };
  connect();
  auto send = [&](const std::string& bytes) {
    if (socket->send(zmq::buffer(bytes), zmq::send_flags::dontwait)) ++sent_;
  };
  const bool eval = mode_ == PeerMode::kEvalSilent || mode_ == PeerMode::kEvalRefusing;
  const wire::Role role = eval                              ? wire::ROLE_EVAL
                          : mode_ == PeerMode::kTaskHoarder ? wire::ROLE_ANY
                                                            : wire::ROLE_TRAIN;
  // A pid of its own per peer (the learner tells peers apart by host and pid): this process's
  // with the peer's number beside it, the same for every hello of this peer.
  static std::atomic<int> peers{0};
  const int pid = (getpid() % 100000) * 1000 + peers.fetch_add(1) % 1000;
  auto hello = [&] {
    wire::Envelope envelope;
    envelope.mutable_hello()->set_host("wire-peer");
    envelope.mutable_hello()->set_pid(pid);
    envelope.mutable_hello()->set_role(role);
    envelope.mutable_hello()->set_envs(envs_);
    send(Encode(envelope));
    ++hellos_;
  };
  if (mode_ != PeerMode::kGarbage) hello();
  auto next_hello = Clock::now() + std::chrono::milliseconds(rehello_ms_);
  uint64_t rejected_for = 0;  // the last version a kRejected peer answered
  auto next_beat = Clock::now();
  while (!stop_.load()) {
    if (paused_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (mode_ == PeerMode::kRehello && Clock::now() >= next_hello) {
      next_hello = Clock::now() + std::chrono::milliseconds(rehello_ms_);
      if (reconnect_) connect();
      hello();
    }
    zmq::pollitem_t item{socket->handle(), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(20));
    zmq::message_t frame;
    while (socket->recv(frame, zmq::recv_flags::dontwait)) {
      wire::Envelope message;
      if (!message.ParseFromArray(frame.data(), static_cast<int>(frame.size()))) continue;
      if (message.has_welcome()) {
        worker_id_ = message.welcome().worker_id();
        learner_version_ = message.welcome().weights().version();
      }
      if (message.has_heartbeat())
        learner_version_ = std::max(learner_version_.load(), message.heartbeat().policy_version());
      if (message.has_reject()) ++rejects_;
      if (message.has_reject() && mode_ != PeerMode::kGarbage) hello();  // forgotten: again
      if (message.has_task()) {
        ++tasks_;
        if (mode_ == PeerMode::kEvalRefusing) {
          wire::Envelope answer;
          answer.mutable_task_result()->set_job_id(message.task().job_id());
          answer.mutable_task_result()->set_task_id(message.task().task_id());
          answer.mutable_task_result()->set_error("this peer refuses every task");
          send(Encode(answer));
        }
      }
    }
    const auto now = Clock::now();
    if (now < next_beat && !deliver_.load()) continue;
    if (deliver_.exchange(false)) {
      wire::Envelope rollout = ValidRollout(envs_, n_steps_, obs_size_, learner_version_.load());
      send(Encode(rollout));
    }
    if (now < next_beat) continue;
    next_beat = now + std::chrono::milliseconds(heartbeat_interval_ms_);
    switch (mode_) {
      case PeerMode::kGarbage:
        for (int i = 0; i < 3; ++i) send(std::string("\xff\x01 not an envelope ") + char('a' + i));
        break;
      case PeerMode::kRejected:
        if (learner_version_.load() != rejected_for && worker_id_.load() != 0) {
          rejected_for = learner_version_.load();
          // One env more than its hello declared: a shape the learner always refuses.
          wire::Envelope wrong = ValidRollout(envs_ + 1, n_steps_, obs_size_, rejected_for);
          send(Encode(wrong));
        }
        [[fallthrough]];
      default: {
        wire::Envelope beat;
        beat.mutable_heartbeat()->set_policy_version(learner_version_.load());
        send(Encode(beat));
      }
    }
  }
}

}  // namespace dronerl
