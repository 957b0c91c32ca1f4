// The learner's gatekeeper: libzmq asks it over inproc://zeromq.zap.01 whether each new
// connection may join; it admits CURVE clients whose public key is on one of its two lists (and
// key-less peers from loopback on the domains that allow them), counts and logs the rest.
//
// Roles: a key on the worker list (security.allowed_keys_file) is a worker and is admitted on
// every domain; a key on the client list (security.client_keys_file) is a status or eval
// client, admitted only on the client domains (control and status, never weights). ZAP tells
// them apart by the socket's domain, and attaches the role to the connection as the ZAP
// metadata property "Role" ("worker", "client", or "loopback" for key-less status), which
// libzmq copies onto every message received from it (AuthenticatedRole()). The learner admits a
// hello only from role "worker": a client may ask for status and send evaluation jobs, never
// train. A key on both lists is a worker.
//
// Fails closed: if the handler thread stops on an error, it keeps its ZAP socket bound and
// answers nothing more, so libzmq admits no new connection (with no handler bound at all,
// libzmq would admit every CURVE client); failed() turns true and failure() says why, and the
// learner exits non-zero. For tests, DRONERL_TEST_ZAP_FAIL_AFTER=N in the environment makes the
// handler fail, as on an internal error, after answering N requests.
//
// Contract:
// - Construct it on the context of the sockets it guards, BEFORE those sockets bind, and
//   destroy it AFTER they close: libzmq admits every connection when no ZAP handler listens.
// - It runs its own thread; the destructor stops and joins it. counts() is thread-safe.
// - The ZAP user id of an admitted CURVE peer is its Z85 public key, so every message the
//   server receives from it carries that key in the "User-Id" property (AuthenticatedKey()).
// - Handshakes that fail before ZAP is asked (a peer without a key, or with the wrong server
//   key) are counted through a socket monitor: call WatchHandshakes() on each guarded socket.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

namespace dronerl {

class ZapAuthenticator {
 public:
  struct Counts {
    uint64_t admitted = 0;           // connections ZAP let in
    uint64_t refused_key = 0;        // CURVE keys not on the allow-list, wrong mechanisms
    uint64_t refused_handshake = 0;  // handshakes failed before ZAP: no key, wrong server key
    uint64_t refused() const { return refused_key + refused_handshake; }
  };

  // `worker_keys` are admitted on every domain, `client_keys` on `client_domains` only.
  // `loopback_null_domains`: ZAP domains on which a peer without a key (NULL mechanism) is
  // admitted when it connects from 127.0.0.0/8 or ::1 (the read-only status socket).
  ZapAuthenticator(zmq::context_t& context, std::set<std::string> worker_keys,
                   std::set<std::string> loopback_null_domains = {},
                   std::set<std::string> client_keys = {},
                   std::set<std::string> client_domains = {});
  ~ZapAuthenticator();
  ZapAuthenticator(const ZapAuthenticator&) = delete;
  ZapAuthenticator& operator=(const ZapAuthenticator&) = delete;

  // Counts failed handshakes on `socket` (of the same context). Call from the thread that owns
  // `socket`, before it binds. `name` appears in the log ("control", "weights", ...).
  void WatchHandshakes(zmq::socket_t& socket, const std::string& name);

  Counts counts() const;

  // True once the handler thread has stopped on an error: no connection is admitted any more.
  bool failed() const { return failed_.load(); }
  std::string failure() const;  // why it stopped ("" while it runs)

 private:
  struct Watched {
    zmq::socket_t monitor;  // PAIR connected to the socket's monitor
    std::string name;
  };
  void Run();
  void Answer();
  void ReadMonitor(Watched& watched);
  bool Decide(const std::string& domain, const std::string& address, const std::string& mechanism,
              const std::string& credentials, std::string* user_id, std::string* role,
              std::string* reason);
  void LogRefusal(const std::string& who, const std::string& why);

  zmq::context_t& context_;
  const std::set<std::string> worker_keys_;
  const std::set<std::string> loopback_null_domains_;
  const std::set<std::string> client_keys_;
  const std::set<std::string> client_domains_;
  int64_t fail_after_ = -1;  // DRONERL_TEST_ZAP_FAIL_AFTER, or -1
  int64_t answered_ = 0;
  zmq::socket_t handler_;  // REP on inproc://zeromq.zap.01, used only by the thread
  std::mutex pending_mutex_;
  std::vector<Watched> pending_;  // monitors handed to the thread
  std::vector<Watched> watched_;  // owned by the thread
  std::set<std::string> logged_;  // peers already logged (bounded), thread only
  std::atomic<uint64_t> admitted_{0}, refused_key_{0}, refused_handshake_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  mutable std::mutex failure_mutex_;
  std::string failure_;
  std::thread thread_;
};

// The ZAP user id that libzmq attached to a received frame: the sender's Z85 public key on a
// CURVE socket, "" on a socket without security. Attribute rollouts to it, never to a claimed id.
std::string AuthenticatedKey(const zmq::message_t& message);

// The role ZAP gave the sender's connection: "worker", "client", "loopback", or "" on a socket
// without security.
std::string AuthenticatedRole(const zmq::message_t& message);
inline constexpr char kWorkerRole[] = "worker";

}  // namespace dronerl
