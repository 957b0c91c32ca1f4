// The learner's gatekeeper: libzmq asks it over inproc://zeromq.zap.01 whether each new
// connection may join; it admits CURVE clients whose public key is on the allow-list (and
// key-less peers from loopback on the domains that allow them), counts and logs the rest.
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

  // `loopback_null_domains`: ZAP domains on which a peer without a key (NULL mechanism) is
  // admitted when it connects from 127.0.0.0/8 or ::1 (the read-only status socket).
  ZapAuthenticator(zmq::context_t& context, std::set<std::string> allowed_keys,
                   std::set<std::string> loopback_null_domains = {});
  ~ZapAuthenticator();
  ZapAuthenticator(const ZapAuthenticator&) = delete;
  ZapAuthenticator& operator=(const ZapAuthenticator&) = delete;

  // Counts failed handshakes on `socket` (of the same context). Call from the thread that owns
  // `socket`, before it binds. `name` appears in the log ("control", "weights", ...).
  void WatchHandshakes(zmq::socket_t& socket, const std::string& name);

  Counts counts() const;

 private:
  struct Watched {
    zmq::socket_t monitor;  // PAIR connected to the socket's monitor
    std::string name;
  };
  void Run();
  void Answer();
  void ReadMonitor(Watched& watched);
  bool Decide(const std::string& domain, const std::string& address, const std::string& mechanism,
              const std::string& credentials, std::string* user_id, std::string* reason);
  void LogRefusal(const std::string& who, const std::string& why);

  zmq::context_t& context_;
  const std::set<std::string> allowed_keys_;
  const std::set<std::string> loopback_null_domains_;
  zmq::socket_t handler_;  // REP on inproc://zeromq.zap.01, used only by the thread
  std::mutex pending_mutex_;
  std::vector<Watched> pending_;  // monitors handed to the thread
  std::vector<Watched> watched_;  // owned by the thread
  std::set<std::string> logged_;  // peers already logged (bounded), thread only
  std::atomic<uint64_t> admitted_{0}, refused_key_{0}, refused_handshake_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The ZAP user id that libzmq attached to a received frame: the sender's Z85 public key on a
// CURVE socket, "" on a socket without security. Attribute rollouts to it, never to a claimed id.
std::string AuthenticatedKey(const zmq::message_t& message);

}  // namespace dronerl
