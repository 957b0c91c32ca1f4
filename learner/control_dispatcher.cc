// ControlDispatcher: framing, decode, sender identity, then one handler per body.
#include "learner/control_dispatcher.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "common/base/log_text.h"
#include "common/net/zmq_sockets.h"

namespace dronerl {

std::string PeerName(const std::string& routing_id) {
  static const char* hex = "0123456789abcdef";
  std::string name;
  for (unsigned char c : routing_id) {
    name += hex[c >> 4];
    name += hex[c & 15];
  }
  return name;
}

namespace {

constexpr size_t kMaxLoggedPeers = 1024;
constexpr int kMaxMessagesPerPoll = 256;  // status requests get a turn even under a flood
constexpr auto kMaxControlTurn = std::chrono::milliseconds(20);  // ... and of big messages

}  // namespace

ControlDispatcher::ControlDispatcher(zmq::socket_t& control, const WireLimits& limits,
                                     WorkerRegistry& registry, const LearnerSecurity& security,
                                     ControlHandlers& handlers, const LearnerClock& clock)
    : control_(control),
      limits_(limits),
      registry_(registry),
      security_(security),
      handlers_(handlers),
      clock_(clock) {}

void ControlDispatcher::SendTo(const std::string& identity, zmq::message_t payload, bool req_peer) {
  control_.send(zmq::buffer(identity), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  if (req_peer)
    control_.send(zmq::message_t(), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  control_.send(payload, zmq::send_flags::dontwait);
}

void ControlDispatcher::HandleTurn() {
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
    const std::string identity = frames_[0].to_string();
    if (frames_.size() == 3 && frames_[1].size() == 0) {
      // A REQ client (dronerl status --learner CONTROL): [id][empty][request].
      const std::string reply = handlers_.StatusReply(frames_[2].to_string_view());
      SendTo(identity, zmq::message_t(reply.data(), reply.size()), /*req_peer=*/true);
      continue;
    }
    if (frames_.size() != 2) {
      CountBadMessage(identity, "message without a payload frame");
      continue;
    }
    Dispatch(identity);
  }
}

void ControlDispatcher::Dispatch(const std::string& identity) {
  const zmq::message_t& payload = frames_[1];
  // With CURVE, libzmq attached the sender's authenticated key; a rollout counts for the
  // key that joined on this connection, never for an id a message claims.
  const std::string key = AuthenticatedKey(payload);
  // A rollout is checked once, in the decode: against the shape this learner expects of the
  // sender when it is a member speaking with its own key, else against the limits alone
  // (it is then refused below for who sent it, not for its shape).
  WorkerRecord* sender = registry_.FindLive(identity);
  const bool member = sender != nullptr && sender->key == key;
  wire::Envelope envelope;
  const Status status =
      DecodeEnvelope(payload.data(), payload.size(), limits_,
                     member ? handlers_.ExpectedRollout(*sender) : RolloutShape{}, &envelope);
  if (!status.ok()) {
    if (sender) registry_.Heard(*sender, clock_.NowMs());
    // Another protocol version: say so, naming both, rather than leave the peer guessing.
    if (auto reject = ProtocolMismatchReject(status, envelope))
      SendTo(identity, EncodeEnvelope(*reject));
    // A member's rollout refused for its contents still shows that the member speaks after
    // its welcome (its envs are built), as any other message of its does.
    if (member && envelope.has_rollout()) sender->ready = true;
    CountBadMessage(identity, status.message());
    return;
  }
  if (envelope.has_hello()) {
    if (!security_.MayTrain(payload)) {
      CountBadMessage(identity,
                      "hello from a client key (security.client_keys_file): "
                      "clients may ask for status and send evaluation jobs, never train");
      return;
    }
    if (const Status s = handlers_.OnHello(identity, envelope.hello(), key); !s.ok())
      CountBadMessage(identity, s.message());
    return;
  }
  if (envelope.has_eval_job()) {  // a client (dronerl eval --learner), not a worker
    handlers_.OnEvalJob(identity, envelope.eval_job());
    return;
  }
  WorkerRecord* worker = sender;
  if (worker && worker->key != key) {
    CountBadMessage(identity, "message from a key other than the one that said hello");
    return;
  }
  if (!worker) {
    wire::Envelope reject;
    reject.mutable_reject()->set_reason("unknown worker: say hello");
    SendTo(identity, EncodeEnvelope(reject));
    return;
  }
  registry_.Heard(*worker, clock_.NowMs());
  worker->ready = true;  // it speaks after its welcome, so its envs are built
  switch (envelope.body_case()) {
    case wire::Envelope::kHeartbeat:
      worker->rss_kb = static_cast<int64_t>(
          std::min<uint64_t>(envelope.heartbeat().rss_kb(), uint64_t{1} << 40));
      break;
    case wire::Envelope::kWeightsRequest:
      handlers_.OnWeightsRequest(identity);
      break;
    case wire::Envelope::kRollout:
      handlers_.OnRollout(*worker, std::move(*envelope.mutable_rollout()));
      break;
    case wire::Envelope::kTaskResult: {
      const Status s = handlers_.OnTaskResult(*worker, envelope.task_result());
      if (!s.ok()) CountBadMessage(identity, s.message());
      break;
    }
    default:
      CountBadMessage(identity, "a message only the learner sends");
      break;
  }
}

void ControlDispatcher::CountBadMessage(const std::string& peer, const std::string& problem) {
  ++bad_messages_;
  auto record = bad_peers_.find(peer);
  if (record == bad_peers_.end()) {
    if (bad_peers_.size() >= kMaxBadPeers) {  // forget the peer quiet for the longest
      auto oldest = std::min_element(bad_peers_.begin(), bad_peers_.end(), [](auto& a, auto& b) {
        return a.second.last_ms < b.second.last_ms;
      });
      bad_peers_.erase(oldest);
    }
    record = bad_peers_.emplace(peer, BadPeerRecord{}).first;
  }
  const WorkerRecord* member = peer.empty() ? nullptr : registry_.FindLive(peer);
  record->second.worker_id = member ? member->id : 0;
  ++record->second.count;
  record->second.last_reason = problem.substr(0, 512);
  record->second.last_ms = clock_.NowMs();
  if (logged_peers_.size() >= kMaxLoggedPeers) logged_peers_.clear();
  if (!logged_peers_.insert(peer).second) return;
  spdlog::warn("bad message from peer {} dropped ({} so far; logged once per peer): {}",
               peer.empty() ? "(unknown)" : PeerName(peer), bad_messages_, EscapeForLog(problem));
}

}  // namespace dronerl
