// Turns learner sockets into CURVE servers guarded by the ZAP handler, and client sockets into
// CURVE clients, from the security options.
#include "common/net/socket_security.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "common/base/json.h"
#include "common/net/zmq_sockets.h"

namespace dronerl {
namespace {

constexpr char kStatusDomain[] = "dronerl.status";

const char* DomainOf(LearnerSocket role) {
  switch (role) {
    case LearnerSocket::kControl:
      return "dronerl.control";
    case LearnerSocket::kWeights:
      return "dronerl.weights";
    case LearnerSocket::kStatus:
      return kStatusDomain;
  }
  return "dronerl";
}

const char* NameOf(LearnerSocket role) {
  switch (role) {
    case LearnerSocket::kControl:
      return "control";
    case LearnerSocket::kWeights:
      return "weights";
    case LearnerSocket::kStatus:
      return "status";
  }
  return "?";
}

}  // namespace

bool IsLoopbackHost(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0;
}

LearnerSecurity::LearnerSecurity(zmq::context_t& context, const SecurityOptions& options,
                                 const std::string& bind_host)
    : options_(options) {
  if (!options_.enabled) {
    if (!IsLoopbackHost(bind_host))
      spdlog::warn(
          "security: binding {} without CURVE keys: anyone who can reach these ports can join "
          "as a worker, send rollouts that change the policy, read the weights and the status, "
          "all in clear text; use this only on a trusted private network, or set "
          "security.enabled with keys from `dronerl keygen`",
          bind_host);
    return;
  }
  options_.Validate();
  keys_ = ReadCurveSecretKeyFile(options_.server_secret_key_file);
  if (!options_.server_public_key_file.empty() &&
      ReadCurveKeyFile(options_.server_public_key_file) != keys_.public_key)
    throw std::runtime_error("security: " + options_.server_public_key_file +
                             " is not the public key of " + options_.server_secret_key_file);
  std::set<std::string> allowed = ReadAllowedKeys(options_.allowed_keys_file);
  allowed_key_count_ = allowed.size();
  if (allowed.empty())
    spdlog::warn("security: the allow-list {} is empty: no worker can join",
                 options_.allowed_keys_file);
  std::set<std::string> clients;
  if (!options_.client_keys_file.empty()) clients = ReadAllowedKeys(options_.client_keys_file);
  client_key_count_ = clients.size();
  std::set<std::string> loopback_domains;
  if (options_.allow_loopback_status) loopback_domains.insert(kStatusDomain);
  // Clients ask for status (on the status or the control socket) and send evaluation jobs
  // (control); they never receive the weights broadcast, and the learner never lets them train.
  std::set<std::string> client_domains = {DomainOf(LearnerSocket::kControl), kStatusDomain};
  authenticator_ =
      std::make_unique<ZapAuthenticator>(context, std::move(allowed), std::move(loopback_domains),
                                         std::move(clients), std::move(client_domains));
  spdlog::info(
      "security: CURVE on, learner public key {}, {} worker keys, {} client keys, status {}",
      keys_.public_key, allowed_key_count_, client_key_count_,
      options_.allow_loopback_status ? "key-less on loopback only" : "needs a key");
}

void LearnerSecurity::Secure(zmq::socket_t& socket, LearnerSocket role) {
  if (!options_.enabled) return;
  socket.set(zmq::sockopt::zap_domain, DomainOf(role));
  if (role == LearnerSocket::kStatus && options_.allow_loopback_status) {
    // NULL mechanism: ZAP is still asked (a domain is set) and admits loopback peers only.
  } else {
    socket.set(zmq::sockopt::curve_server, true);
    socket.set(zmq::sockopt::curve_secretkey, keys_.secret_key);
    socket.set(zmq::sockopt::curve_publickey, keys_.public_key);
  }
  authenticator_->WatchHandshakes(socket, NameOf(role));
}

bool LearnerSecurity::Keyless(LearnerSocket role) const {
  return !options_.enabled || (role == LearnerSocket::kStatus && options_.allow_loopback_status);
}

std::string LearnerSecurity::StatusBindHost(const std::string& bind_host) const {
  return options_.enabled && options_.allow_loopback_status ? "127.0.0.1" : bind_host;
}

bool LearnerSecurity::failed() const {
  return authenticator_ && authenticator_->failed();
}

std::string LearnerSecurity::failure() const {
  return authenticator_ ? authenticator_->failure() : "";
}

bool LearnerSecurity::MayTrain(const zmq::message_t& message) const {
  return !options_.enabled || AuthenticatedRole(message) == kWorkerRole;
}

ZapAuthenticator::Counts LearnerSecurity::counts() const {
  return authenticator_ ? authenticator_->counts() : ZapAuthenticator::Counts{};
}

const char* LearnerSecurity::status_access() const {
  return !options_.enabled ? "open" : (options_.allow_loopback_status ? "loopback" : "curve");
}

std::string LearnerSecurity::StatusJson() const {
  const auto c = counts();
  return Json{{"enabled", options_.enabled},
              {"allowed_keys", allowed_key_count_},
              {"client_keys", client_key_count_},
              {"admitted", c.admitted},
              {"refused", c.refused()},
              {"refused_key", c.refused_key},
              {"refused_handshake", c.refused_handshake},
              {"status_access", status_access()}}
      .dump();
}

void SecureClientSocket(zmq::socket_t& socket, const CurveClientOptions& options) {
  if (!options.enabled()) return;
  if (options.server_public_key_file.empty() || options.secret_key_file.empty())
    throw std::runtime_error(
        "security: a CURVE client needs both the learner's public key file and its own secret "
        "key file");
  const std::string server_key = ReadCurveKeyFile(options.server_public_key_file);
  const CurveKeyPair keys = ReadCurveSecretKeyFile(options.secret_key_file);
  socket.set(zmq::sockopt::curve_serverkey, server_key);
  socket.set(zmq::sockopt::curve_publickey, keys.public_key);
  socket.set(zmq::sockopt::curve_secretkey, keys.secret_key);
}

void UseClientKeys(const CurveClientOptions& options) {
  if (!options.enabled()) return;
  zmq::context_t probe;  // read and check the key files now, not at the first connect
  zmq::socket_t socket(probe, zmq::socket_type::dealer);
  SecureClientSocket(socket, options);
  SetSocketSecurityHook(
      [options](zmq::socket_t& s, SocketSide) { SecureClientSocket(s, options); });
}

}  // namespace dronerl
