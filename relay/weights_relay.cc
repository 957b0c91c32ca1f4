// WeightsRelay: SUB (conflated) -> XPUB, with subscriber counting from the XPUB's frames.
#include "relay/weights_relay.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <vector>

#include "common/net/zmq_sockets.h"

namespace dronerl {

WeightsRelay::WeightsRelay(WeightsRelayOptions options) : options_(std::move(options)) {
  if (options_.downstream_security.enabled)
    security_ = std::make_unique<LearnerSecurity>(context_, options_.downstream_security,
                                                  options_.bind_host);
  SocketSettings settings;
  settings.linger_ms = 0;
  settings.kernel_buffer_bytes = 4 << 20;  // a weights broadcast in one go (zmq_sockets.h)
  // As the learner's sockets do: up to twice the limit a message is read and dropped here;
  // beyond that libzmq drops the connection while reading the size (then Run reconnects).
  settings.max_message_bytes = 2 * options_.max_message_bytes;
  settings.receive_hwm = 1;
  upstream_ = MakeSocket(context_, zmq::socket_type::sub, SocketSide::kClient, settings);
  // Only the newest broadcast waits here: the relay never builds a backlog of old weights.
  upstream_.set(zmq::sockopt::conflate, 1);
  upstream_.set(zmq::sockopt::subscribe, "");
  SecureClientSocket(upstream_, options_.upstream_keys);
  settings.max_message_bytes = 4096;  // from workers: subscription frames only
  settings.send_hwm = 4;              // per worker: a slow one misses broadcasts, holds none
  settings.receive_hwm = 100;
  settings.send_timeout_ms = 0;
  downstream_ = MakeSocket(context_, zmq::socket_type::xpub, SocketSide::kServer, settings);
  // Every subscription and unsubscription reaches the relay, so it counts its workers.
  downstream_.set(zmq::sockopt::xpub_verbose, 1);
  downstream_.set(zmq::sockopt::xpub_verboser, 1);
  if (security_) {
    security_->Secure(downstream_, LearnerSocket::kWeights);
    endpoint_ = BindTcp(downstream_, options_.bind_host, options_.port);
  } else {
    // Key-less: a peer's frames marked MORE and never the last would stay in the XPUB.
    ZmtpFrameLimits frame_limits;
    frame_limits.max_frame_bytes = settings.max_message_bytes;
    guard_ = BindBehindGuard(downstream_, "relay", options_.bind_host, options_.port, frame_limits,
                             &endpoint_);
  }
  upstream_.connect(options_.upstream);
}

WeightsRelay::~WeightsRelay() = default;

void WeightsRelay::ReadSubscriptions() {
  zmq::message_t frame;
  while (downstream_.recv(frame, zmq::recv_flags::dontwait)) {
    // XPUB frames: 1 then the topic for a subscription, 0 then the topic for its end.
    if (frame.size() < 1) continue;
    const uint8_t kind = *static_cast<const uint8_t*>(frame.data());
    const int before = subscribers_;
    if (kind == 1) ++subscribers_;
    if (kind == 0 && subscribers_ > 0) --subscribers_;
    if (subscribers_ != before) spdlog::info("relay: {} subscribers", subscribers_);
  }
}

int WeightsRelay::Run(const std::atomic<bool>& stop) {
  spdlog::info("relay: weights of {} republished on {}", options_.upstream, endpoint_);
  std::vector<zmq::message_t> frames;
  zmq::pollitem_t items[] = {{upstream_.handle(), 0, ZMQ_POLLIN, 0},
                             {downstream_.handle(), 0, ZMQ_POLLIN, 0}};
  auto last_heard = std::chrono::steady_clock::now();
  while (!stop.load()) {
    Poll(items, 2, std::chrono::milliseconds(100));
    ReadSubscriptions();
    // libzmq does not reconnect a connection it dropped for a protocol error (a message over
    // ZMQ_MAXMSGSIZE is one), so after a silence the relay connects afresh. A learner that is
    // merely idle loses nothing by it: its next broadcast finds the new connection.
    const auto now = std::chrono::steady_clock::now();
    if (now - last_heard > kReconnectAfterSilence) {
      upstream_.disconnect(options_.upstream);
      upstream_.connect(options_.upstream);
      last_heard = now;
      ++reconnects_;
    }
    ReceiveStatus received;
    while ((received = ReceiveMessage(upstream_, static_cast<size_t>(options_.max_message_bytes), 1,
                                      &frames)) != ReceiveStatus::kNothing) {
      last_heard = std::chrono::steady_clock::now();
      if (received != ReceiveStatus::kOk) {
        ++dropped_;
        continue;
      }
      // dontwait: a worker whose queue is full misses this one (it asks the learner for it).
      (void)SendFrame(downstream_, zmq::buffer(frames[0].data(), frames[0].size()),
                      zmq::send_flags::dontwait);
      ++forwarded_;
    }
  }
  spdlog::info(
      "relay: stopped after {} broadcasts forwarded ({} dropped, {} upstream reconnects), {} "
      "subscribers",
      forwarded_, dropped_, reconnects_, subscribers_);
  return 0;
}

}  // namespace dronerl
