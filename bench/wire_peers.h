// Misbehaving peers on a learner's control socket, written from proto/wire.proto alone, for
// the fault benchmarks (silent-peer, chaos) and the system tests. Each runs on its own thread
// with its own ZeroMQ context until stopped or destroyed:
//   kSilent   says hello as a training worker, then only heartbeats (never a rollout);
//   kRejected says hello as a training worker and answers every weights version with a
//             rollout of the wrong shape (always refused as a bad message);
//   kGarbage  sends bytes that are no envelope, a few per heartbeat interval;
//   kEvalSilent / kEvalRefusing say hello as an eval worker, then ignore every task or
//             answer each with an error;
//   kTaskHoarder says hello with role "any", heartbeats, takes every task (the periodic
//             check's background tasks too) and never answers one;
//   kRehello  says hello as a training worker every `rehello_ms` (on a new connection each
//             time with `reconnect`), heartbeats, and never sends a rollout.
// A peer may also deliver one well-formed rollout on demand (DeliverRollout), e.g. to show a
// lagging peer re-entering the barrier.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace dronerl {

enum class PeerMode {
  kSilent,
  kRejected,
  kGarbage,
  kEvalSilent,
  kEvalRefusing,
  kTaskHoarder,
  kRehello
};

class WirePeer {
 public:
  // Connects to `control` (tcp://HOST:PORT) and starts at once. `envs`, `n_steps` and
  // `obs_size` shape the rollouts it claims to step.
  WirePeer(std::string control, PeerMode mode, int envs = 2, int n_steps = 5, int obs_size = 12,
           int heartbeat_interval_ms = 100, int rehello_ms = 4000, bool reconnect = false);
  ~WirePeer();  // stops the thread
  WirePeer(const WirePeer&) = delete;
  WirePeer& operator=(const WirePeer&) = delete;

  void Stop();
  // While paused the peer sends nothing (and reads nothing); resumed, it goes on as before (a
  // learner that dropped it meanwhile rejects its heartbeat, and it says hello again).
  void Pause(bool paused) { paused_.store(paused); }
  bool welcomed() const { return worker_id_.load() != 0; }
  uint32_t worker_id() const { return worker_id_.load(); }
  // The newest policy version the learner told it (heartbeats, weights, welcome).
  uint64_t learner_version() const { return learner_version_.load(); }
  // Asks the thread to send one valid rollout tagged with learner_version().
  void DeliverRollout() { deliver_.store(true); }
  int64_t messages_sent() const { return sent_.load(); }
  int64_t tasks_seen() const { return tasks_.load(); }
  int64_t hellos_sent() const { return hellos_.load(); }
  int64_t rejects_seen() const { return rejects_.load(); }

 private:
  void Loop();

  std::string control_;
  PeerMode mode_;
  int envs_, n_steps_, obs_size_, heartbeat_interval_ms_, rehello_ms_;
  bool reconnect_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> deliver_{false};
  std::atomic<bool> paused_{false};
  std::atomic<uint32_t> worker_id_{0};
  std::atomic<uint64_t> learner_version_{0};
  std::atomic<int64_t> sent_{0};
  std::atomic<int64_t> tasks_{0};
  std::atomic<int64_t> hellos_{0};
  std::atomic<int64_t> rejects_{0};
  std::thread thread_;
};

}  // namespace dronerl
