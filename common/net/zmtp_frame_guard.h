// ZmtpFrameGuard: a TCP front for a NULL-mechanism ZeroMQ socket that bounds what a peer can
// make libzmq hold. Data flow: peer -> the guard's TCP listener -> a ZmtpInboundMeter per
// connection (zmtp_inbound_meter.h) -> the socket's private ipc endpoint; replies go back
// unread. A connection whose unfinished message passes the limits (frames marked MORE and
// never the last: libzmq keeps them all), whose frame is too big or whose greeting is not
// ZMTP 3 is closed at once, and libzmq discards the partial message it held for it.
//
// Usage (the ZeroMQ socket binds the inner endpoint; peers connect to endpoint()):
//   ZmtpFrameGuard guard("status", "127.0.0.1", 0, limits);
//   status.bind(guard.inner_endpoint());
//   publish(guard.endpoint());
//
// What it bounds: per connection, the meter's limits plus two 256 KiB buffers; connections
// beyond max_connections are refused on accept. The inner endpoint lives in a directory of
// mode 0700 that only this process's user can enter, so no peer reaches the socket around
// the guard; a directory that a guard killed before its destructor left behind is removed by
// the next guard of the same name, once a minute old and with nobody listening. Under CURVE a
// message's MORE flag is encrypted: CURVE sockets bind directly (their handshake admits no frame
// before ZAP does).
//
// Thread safety: one thread of its own moves the bytes; the public methods may be called from
// any thread. The destructor stops and joins it, closes every connection and removes the
// endpoint's directory.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "common/net/zmtp_inbound_meter.h"

namespace dronerl {

class ZmtpFrameGuard {
 public:
  // Listens on tcp://host:port (port 0: a free port; host "*" or "0.0.0.0": every IPv4
  // address) and starts the thread. `name` names the socket in log lines. Throws
  // std::runtime_error when the address does not resolve or the bind fails.
  ZmtpFrameGuard(std::string name, const std::string& host, int port, const ZmtpFrameLimits& limits,
                 int max_connections = 512);
  ~ZmtpFrameGuard();
  ZmtpFrameGuard(const ZmtpFrameGuard&) = delete;
  ZmtpFrameGuard& operator=(const ZmtpFrameGuard&) = delete;

  // Where peers connect, as libzmq writes a bound endpoint: tcp://ADDRESS:PORT.
  const std::string& endpoint() const { return endpoint_; }
  // ipc://PATH, for the guarded ZeroMQ socket to bind (once, before peers arrive: until then
  // a peer's connection is closed and its ZeroMQ socket reconnects).
  const std::string& inner_endpoint() const { return inner_endpoint_; }

  // Connections closed because they passed a limit, and refused over max_connections.
  uint64_t connections_cut() const { return cut_.load(); }
  uint64_t connections_refused() const { return refused_.load(); }

 private:
  void Run();

  std::string name_;
  ZmtpFrameLimits limits_;
  int max_connections_;
  int listen_fd_ = -1;
  int wake_fds_[2] = {-1, -1};  // a byte on [1] wakes the thread to stop
  std::string dir_;
  std::string inner_path_;
  std::string endpoint_;
  std::string inner_endpoint_;
  std::atomic<uint64_t> cut_{0};
  std::atomic<uint64_t> refused_{0};
  std::thread thread_;  // last: it starts once everything above is set
};

// Binds `socket` behind a new guard listening on tcp://host:port, writes the endpoint peers
// connect to into `endpoint`, and returns the guard: keep it as long as the socket serves.
// Throws as the guard does, or zmq::error_t when the socket cannot bind its inner endpoint.
std::unique_ptr<ZmtpFrameGuard> BindBehindGuard(zmq::socket_t& socket, std::string name,
                                                const std::string& host, int port,
                                                const ZmtpFrameLimits& limits,
                                                std::string* endpoint);

}  // namespace dronerl
