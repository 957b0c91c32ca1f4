// The learner's control ROUTER, one turn at a time: receives each message ([identity][payload],
// or a REQ status client's [identity][empty][request]), decodes it with this learner's limits
// (a member's rollout against the shape the learner expects of it, the one check a rollout
// gets), establishes who sent it (a hello may train only from a worker key; a member speaks with
// the key it joined with; an unknown peer is told to say hello), and hands each body to its
// handler. A bad message is counted (in all, and per peer with its last reason, for the
// status), logged once per peer and dropped, never fatal; one of another protocol version is
// answered with a Reject naming both versions. Every ROUTER send goes through SendTo.
// Single-threaded (the learner server's loop).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>
#include <zmq.hpp>

#include "common/base/status.h"
#include "common/net/socket_security.h"
#include "common/wire/wire.h"
#include "learner/learner_clock.h"
#include "learner/worker_registry.h"

namespace dronerl {

// What the dispatcher hands on, body by body (the learner server implements it).
class ControlHandlers {
 public:
  virtual ~ControlHandlers() = default;
  virtual std::string StatusReply(std::string_view request) const = 0;  // a REQ client's
  // Ok, or why the hello was refused (counted as a bad message; no welcome).
  virtual Status OnHello(const std::string& identity, const wire::Hello& hello,
                         const std::string& key) = 0;
  virtual void OnEvalJob(const std::string& identity, const wire::EvalJob& job) = 0;
  // The shape `member`'s rollouts must have; a decoded one then goes to OnRollout.
  virtual RolloutShape ExpectedRollout(const WorkerRecord& member) const = 0;
  virtual void OnRollout(WorkerRecord& member, wire::Rollout&& rollout) = 0;
  virtual void OnWeightsRequest(const std::string& identity) = 0;
  virtual Status OnTaskResult(WorkerRecord& member, const wire::TaskResult& result) = 0;
};

// A routing id as the log and the status name a peer: hex.
std::string PeerName(const std::string& routing_id);

// A peer whose messages were bad: how many, the last reason, and when (status bad_peers).
struct BadPeerRecord {
  uint32_t worker_id = 0;  // the member on its connection at the last one; 0: none
  uint64_t count = 0;
  std::string last_reason;
  int64_t last_ms = 0;
};

class ControlDispatcher {
 public:
  ControlDispatcher(zmq::socket_t& control, const WireLimits& limits, WorkerRegistry& registry,
                    const LearnerSecurity& security, ControlHandlers& handlers,
                    const LearnerClock& clock);

  // Handles what is waiting, up to a bounded turn (so that status requests get theirs).
  void HandleTurn();

  // The one ROUTER send: [identity][payload], or for a REQ peer [identity][empty][payload].
  // Never blocks: a message to a gone or full peer is dropped, which heartbeats cover.
  void SendTo(const std::string& identity, zmq::message_t payload, bool req_peer = false);
  void SendTo(const std::string& identity, const std::string& bytes) {
    SendTo(identity, zmq::message_t(bytes.data(), bytes.size()));
  }

  void CountBadMessage(const std::string& peer, const std::string& problem);
  uint32_t bad_messages() const { return bad_messages_; }
  // By routing id: the newest kMaxBadPeers peers with a bad message.
  const std::map<std::string, BadPeerRecord>& bad_peers() const { return bad_peers_; }
  static constexpr size_t kMaxBadPeers = 64;

 private:
  void Dispatch(const std::string& identity);  // frames_ holds [identity][payload]

  zmq::socket_t& control_;
  const WireLimits& limits_;
  WorkerRegistry& registry_;
  const LearnerSecurity& security_;
  ControlHandlers& handlers_;
  const LearnerClock& clock_;
  std::vector<zmq::message_t> frames_;
  uint32_t bad_messages_ = 0;
  std::set<std::string> logged_peers_;  // peers whose bad message was logged already
  std::map<std::string, BadPeerRecord> bad_peers_;
};

}  // namespace dronerl
