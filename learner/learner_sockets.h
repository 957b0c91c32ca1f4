// The learner's three ZeroMQ sockets, bound: the control ROUTER (every peer's messages), the
// weights PUB (one broadcast per update) and the status REP (JSON on request), each on its
// configured port, behind CURVE where the run has keys, else behind a frame guard.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "common/app/config.h"
#include "common/net/socket_security.h"
#include "common/net/zmtp_frame_guard.h"

namespace dronerl {

struct LearnerEndpoints {
  std::string control;
  std::string weights;
  std::string status;
  std::string metrics;  // http://HOST:PORT/metrics, "" when cluster.metrics_port is -1
};

class LearnerSockets {
 public:
  // Binds on cluster.bind_host (status on security's status host) and the configured ports; a
  // control message of more than `max_message_bytes` is for the dispatcher to count and drop.
  // Throws std::runtime_error / zmq::error_t when a socket cannot bind.
  LearnerSockets(const Config& config, int64_t max_message_bytes);

  zmq::socket_t& control() { return control_; }
  zmq::socket_t& weights() { return weights_; }
  zmq::socket_t& status() { return status_; }
  LearnerSecurity& security() { return security_; }
  const LearnerSecurity& security() const { return security_; }
  // control, weights and status; metrics is the server's to fill in.
  const LearnerEndpoints& endpoints() const { return endpoints_; }

  // The ZAP handler stopped: no peer may wait on a socket that nobody answers.
  void Close();

 private:
  std::string Bind(zmq::socket_t& socket, LearnerSocket role, const char* name,
                   const std::string& host, int port, int64_t max_frame_bytes);

  zmq::context_t context_;
  LearnerSecurity security_;  // before the sockets: its ZAP handler must outlive them
  // Before the sockets, so torn down after them: the key-less sockets' TCP fronts.
  std::vector<std::unique_ptr<ZmtpFrameGuard>> guards_;
  zmq::socket_t control_;
  zmq::socket_t weights_;
  zmq::socket_t status_;
  LearnerEndpoints endpoints_;
};

}  // namespace dronerl
