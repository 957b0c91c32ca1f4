// Socket creation with dronerl's options and the security hook; bounded multipart receive.
#include "common/net/zmq_sockets.h"

#include <cerrno>

namespace dronerl {
namespace {

SocketSecurityHook& Hook() {
  static SocketSecurityHook hook;
  return hook;
}

}  // namespace

void SetSocketSecurityHook(SocketSecurityHook hook) {
  Hook() = std::move(hook);
}

zmq::socket_t MakeSocket(zmq::context_t& context, zmq::socket_type type, SocketSide side,
                         const SocketSettings& settings) {
  zmq::socket_t socket(context, type);
  socket.set(zmq::sockopt::linger, settings.linger_ms);
  socket.set(zmq::sockopt::sndhwm, settings.send_hwm);
  socket.set(zmq::sockopt::rcvhwm, settings.receive_hwm);
  socket.set(zmq::sockopt::sndtimeo, settings.send_timeout_ms);
  socket.set(zmq::sockopt::maxmsgsize, settings.max_message_bytes);
  if (settings.kernel_buffer_bytes > 0) {
    socket.set(zmq::sockopt::sndbuf, settings.kernel_buffer_bytes);
    socket.set(zmq::sockopt::rcvbuf, settings.kernel_buffer_bytes);
  }
  if (settings.heartbeat_interval_ms > 0) {
    socket.set(zmq::sockopt::heartbeat_ivl, settings.heartbeat_interval_ms);
    socket.set(zmq::sockopt::heartbeat_timeout, settings.heartbeat_interval_ms * 4);
    socket.set(zmq::sockopt::heartbeat_ttl, settings.heartbeat_interval_ms * 4);
  }
  if (Hook()) Hook()(socket, side);
  return socket;
}

zmq::message_t SharedMessage(std::shared_ptr<const std::string> bytes) {
  auto owner = std::make_unique<std::shared_ptr<const std::string>>(std::move(bytes));
  zmq::message_t message(
      const_cast<char*>((*owner)->data()), (*owner)->size(),
      [](void*, void* hint) { delete static_cast<std::shared_ptr<const std::string>*>(hint); },
      owner.get());
  (void)owner.release();  // libzmq frees it once the last copy has gone out
  return message;
}

std::string BindTcp(zmq::socket_t& socket, const std::string& host, int port) {
  socket.bind("tcp://" + host + ":" + (port == 0 ? std::string("*") : std::to_string(port)));
  return socket.get(zmq::sockopt::last_endpoint);
}

int Poll(zmq::pollitem_t* items, size_t count, std::chrono::milliseconds timeout) {
  try {
    return zmq::poll(items, count, timeout);
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return 0;
    throw;
  }
}

bool SendFrame(zmq::socket_t& socket, zmq::const_buffer data, zmq::send_flags flags) {
  try {
    return socket.send(data, flags).has_value();
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
}

ReceiveStatus ReceiveMessage(zmq::socket_t& socket, size_t max_total_bytes, size_t max_frames,
                             std::vector<zmq::message_t>* frames) {
  frames->clear();
  size_t total = 0;
  bool too_large = false;
  bool too_many = false;
  while (true) {
    zmq::message_t frame;
    const bool first = frames->empty() && !too_large && !too_many;
    zmq::recv_result_t received;
    try {
      // The first frame without waiting; the rest of a multipart message is already here.
      received = socket.recv(frame, first ? zmq::recv_flags::dontwait : zmq::recv_flags::none);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR || !first) throw;
      return ReceiveStatus::kNothing;
    }
    if (!received) return ReceiveStatus::kNothing;  // only possible before the first frame
    total += frame.size();
    const bool more = frame.more();
    if (total > max_total_bytes) too_large = true;
    if (frames->size() >= max_frames) too_many = true;
    if (!too_large && !too_many) frames->push_back(std::move(frame));
    if (!more) break;
  }
  if (too_large || too_many) {
    frames->clear();
    return too_large ? ReceiveStatus::kTooLarge : ReceiveStatus::kTooManyFrames;
  }
  return ReceiveStatus::kOk;
}

}  // namespace dronerl
