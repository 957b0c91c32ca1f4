// LearnerSockets: each socket's limits and I/O thread, then each bound, keyed or guarded.
#include "learner/learner_sockets.h"

#include "common/net/zmq_sockets.h"

namespace dronerl {

LearnerSockets::LearnerSockets(const Config& config, int64_t max_message_bytes)
    : context_(2),  // two I/O threads: status answers never queue behind a big message
      security_(context_, config.security, config.cluster.bind_host) {
  const auto& c = config.cluster;
  SocketSettings settings;
  settings.linger_ms = 0;
  settings.send_timeout_ms = 100;
  settings.heartbeat_interval_ms = c.heartbeat_interval_ms;
  // The socket's ceiling is twice the message limit: between the two a message is received,
  // counted and dropped; beyond it libzmq drops the sender's connection before buffering.
  settings.max_message_bytes = 2 * max_message_bytes;
  settings.receive_hwm = 100;
  settings.kernel_buffer_bytes = 4 << 20;  // a weights broadcast in one go (zmq_sockets.h)
  control_ = MakeSocket(context_, zmq::socket_type::router, SocketSide::kServer, settings);
  weights_ = MakeSocket(context_, zmq::socket_type::pub, SocketSide::kServer, settings);
  const int64_t control_frame_bytes = settings.max_message_bytes;
  settings.max_message_bytes = 4096;  // status requests are one word
  settings.kernel_buffer_bytes = 0;
  status_ = MakeSocket(context_, zmq::socket_type::rep, SocketSide::kServer, settings);
  // Status on I/O thread 2, the peers' traffic on thread 1: while thread 1 reads a 60 MB
  // message from a peer, status still answers within milliseconds.
  control_.set(zmq::sockopt::affinity, uint64_t{1});
  weights_.set(zmq::sockopt::affinity, uint64_t{1});
  status_.set(zmq::sockopt::affinity, uint64_t{2});
  // From workers the weights socket hears subscriptions only.
  endpoints_.control = Bind(control_, LearnerSocket::kControl, "control", c.bind_host,
                            c.control_port, control_frame_bytes);
  endpoints_.weights =
      Bind(weights_, LearnerSocket::kWeights, "weights", c.bind_host, c.weights_port, 4096);
  endpoints_.status = Bind(status_, LearnerSocket::kStatus, "status",
                           security_.StatusBindHost(c.bind_host), c.status_port, 4096);
}

std::string LearnerSockets::Bind(zmq::socket_t& socket, LearnerSocket role, const char* name,
                                 const std::string& host, int port, int64_t max_frame_bytes) {
  if (!security_.Keyless(role)) {
    security_.Secure(socket, role);
    return BindTcp(socket, host, port);
  }
  // A key-less socket takes frames from anyone who connects, and libzmq keeps every frame of
  // an unfinished message: it binds behind a guard that bounds it (zmtp_frame_guard.h).
  ZmtpFrameLimits frame_limits;
  frame_limits.max_frame_bytes = max_frame_bytes;
  std::string endpoint;
  guards_.push_back(BindBehindGuard(socket, name, host, port, frame_limits, &endpoint));
  return endpoint;
}

void LearnerSockets::Close() {
  control_.close();
  weights_.close();
  status_.close();
}

}  // namespace dronerl
