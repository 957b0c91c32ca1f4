// One weights copy per host: the ZeroMQ guide's proxy pattern. The learner's weights PUB ->
// this relay's SUB (one subscriber on the learner's link, whatever the host runs) -> its PUB
// (an XPUB, so that it sees its subscribers) -> the host's workers, which connect their weights
// SUB here (dronerl-worker --weights-endpoint) instead of to the learner. The relay forwards
// each broadcast's bytes unchanged: it parses nothing, and every worker still checks each
// message as it decodes it (common/wire/wire.h), so the trust boundary stays at the worker.
//
// What it holds is bounded: a message over max_message_bytes is dropped, one over twice that
// drops the learner's connection while its size is read (ZMQ_MAXMSGSIZE, as the learner's
// sockets do; the relay reconnects after kReconnectAfterSilence), the upstream queue holds
// only the newest broadcast (ZMQ_CONFLATE: a worker wants the latest weights, never a
// backlog), each subscriber's queue a few messages (a slow worker misses broadcasts and asks
// the learner on its control socket, as it would behind the learner's own PUB), and
// subscription frames are tiny.
//
// Security (CURVE): towards the learner the relay is a client with its own key pair, whose
// public key must be on the learner's allow-list; towards its workers it is a CURVE server with
// a key pair of its own and the workers' allow-list (LearnerSecurity's ZAP handler). Both off
// when no key files are named.
//
// Thread safety: one thread constructs it and calls Run().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <zmq.hpp>

#include "common/net/security_options.h"
#include "common/net/socket_security.h"
#include "common/net/zmtp_frame_guard.h"

namespace dronerl {

struct WeightsRelayOptions {
  std::string upstream;                           // the learner's weights endpoint, tcp://HOST:PORT
  std::string bind_host = "127.0.0.1";            // where the workers reach it: the host's own
  int port = 0;                                   // 0 = a free port the system picks
  int64_t max_message_bytes = int64_t{64} << 20;  // cluster.max_message_mb's default
  CurveClientOptions upstream_keys;  // the learner's public key and this relay's secret key
  // Downstream CURVE server: enabled, the relay's own key pair and the workers' allow-list
  // (server_secret_key_file, server_public_key_file, allowed_keys_file).
  SecurityOptions downstream_security;
};

class WeightsRelay {
 public:
  // Binds the downstream socket and connects to the upstream one. Throws std::runtime_error
  // (bad key files) or zmq::error_t (the bind fails) at start-up.
  explicit WeightsRelay(WeightsRelayOptions options);
  ~WeightsRelay();

  // The endpoint the workers connect to, as bound (tcp://HOST:PORT).
  const std::string& endpoint() const { return endpoint_; }

  // Forwards broadcasts until `stop` becomes true (polled every 100 ms); returns 0.
  int Run(const std::atomic<bool>& stop);

  int64_t forwarded() const { return forwarded_; }  // broadcasts received and republished
  int64_t dropped() const { return dropped_; }      // over max_message_bytes, not forwarded
  int subscribers() const { return subscribers_; }  // the workers subscribed now

  // After this long without a broadcast the relay connects to the learner afresh.
  static constexpr std::chrono::seconds kReconnectAfterSilence{5};

 private:
  void ReadSubscriptions();

  WeightsRelayOptions options_;
  zmq::context_t context_{1};
  std::unique_ptr<LearnerSecurity> security_;  // declared before the sockets it secures
  // Without downstream keys, the TCP front that bounds what a worker's connection can make the
  // XPUB hold (zmtp_frame_guard.h); declared before the sockets, so torn down after them.
  std::unique_ptr<ZmtpFrameGuard> guard_;
  zmq::socket_t upstream_;
  zmq::socket_t downstream_;
  std::string endpoint_;
  int64_t forwarded_ = 0;
  int64_t dropped_ = 0;
  int subscribers_ = 0;
  int64_t reconnects_ = 0;
};

}  // namespace dronerl
