// The one hook between sockets and security. The learner passes each of its sockets through
// LearnerSecurity::Secure() before bind() (learner/learner_server.cc); workers and clients
// install SecureClientSocket() as the socket factory's hook (common/zmq_sockets.h), so every
// socket they make is a CURVE client. With security off both are no-ops (and the learner warns
// when it binds beyond loopback).
//
//   LearnerSecurity security(context, config.security, config.cluster.bind_host);  // first
//   security.Secure(control, LearnerSocket::kControl);  control.bind(...);
//   security.Secure(weights, LearnerSocket::kWeights);  weights.bind(...);
//   security.Secure(status, LearnerSocket::kStatus);
//   status.bind("tcp://" + security.StatusBindHost(bind_host) + ":" + port);
//   ... on each received control frame: AuthenticatedKey(frame) names the worker's key.
//
//   SetSocketSecurityHook([keys](zmq::socket_t& s, SocketSide) { SecureClientSocket(s, keys); });
#pragma once

#include <string>
#include <zmq.hpp>

#include "common/net/curve_keys.h"
#include "common/net/security_options.h"
#include "common/net/zap_authenticator.h"

namespace dronerl {

enum class LearnerSocket { kControl, kWeights, kStatus };

// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackHost(const std::string& host);

// Owns the learner's key pair and its ZAP handler. Threading: construct and call Secure() on the
// thread that owns the sockets; counts()/StatusJson() from any thread. Lifetime: declare it
// before the sockets it secures, so it outlives them (see ZapAuthenticator).
class LearnerSecurity {
 public:
  // Reads the key files and the allow-list; throws std::runtime_error naming the file on bad
  // input, or when the public key file does not match the secret key. With security off and a
  // non-loopback `bind_host`, logs a warning that names the risk.
  LearnerSecurity(zmq::context_t& context, const SecurityOptions& options,
                  const std::string& bind_host);

  // Makes `socket` a CURVE server (control, weights; status when it needs keys) or a key-less
  // loopback-only socket (status with allow_loopback_status). Call before bind().
  void Secure(zmq::socket_t& socket, LearnerSocket role);

  // Whether `role`'s socket speaks the NULL mechanism: every socket without security, and the
  // status socket with allow_loopback_status. Any peer that connects to such a socket can send
  // it frames, so it binds behind a ZmtpFrameGuard (zmtp_frame_guard.h), which alone enforces
  // the loopback-only rule there (it listens on StatusBindHost); Secure() is for the others.
  bool Keyless(LearnerSocket role) const;

  // Where the status socket binds: 127.0.0.1 when status is served key-less on loopback.
  std::string StatusBindHost(const std::string& bind_host) const;

  bool enabled() const { return options_.enabled; }
  const std::string& public_key() const { return keys_.public_key; }
  size_t allowed_key_count() const { return allowed_key_count_; }  // worker keys
  size_t client_key_count() const { return client_key_count_; }    // status and eval clients
  // True once the ZAP handler has stopped on an error (it then admits nobody): the learner
  // must exit. failure() says why.
  bool failed() const;
  std::string failure() const;
  // Whether the sender of `message` (a frame from the control socket) may join as a worker:
  // always without security; with it, only a key of security.allowed_keys_file.
  bool MayTrain(const zmq::message_t& message) const;
  // "open" (security off), "loopback" (key-less status on 127.0.0.1) or "curve".
  const char* status_access() const;
  ZapAuthenticator::Counts counts() const;

  // For the status JSON: {"enabled":true,"allowed_keys":N,"client_keys":C,"admitted":A,"refused":R,
  // "refused_key":K,"refused_handshake":H,"status_access":"loopback"|"curve"|"open"}.
  std::string StatusJson() const;

 private:
  SecurityOptions options_;
  CurveKeyPair keys_;
  size_t allowed_key_count_ = 0;
  size_t client_key_count_ = 0;
  std::unique_ptr<ZapAuthenticator> authenticator_;
};

// Makes `socket` a CURVE client of the learner whose public key file is named in `options`,
// with the client's own key pair. A no-op when `options` names no files. Throws
// std::runtime_error when only one of the two files is given or a file is bad. Call before
// connect().
void SecureClientSocket(zmq::socket_t& socket, const CurveClientOptions& options);

// For a client program (worker, dronerl status, dronerl eval --learner): checks the key files
// once (throws std::runtime_error on a bad one) and makes every socket MakeSocket creates from
// now on a CURVE client with them. A no-op when `options` names no files.
void UseClientKeys(const CurveClientOptions& options);

}  // namespace dronerl
