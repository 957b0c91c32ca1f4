// The one place where dronerl creates ZeroMQ sockets: every socket gets linger, high-water
// marks, send/receive time-outs, a message size ceiling and ZMTP heartbeats here, and then the
// security hook (CURVE, installed by the cluster layer) before it binds or connects.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>

namespace dronerl {

// Which end of a connection a socket is: the learner binds servers, everyone else connects.
enum class SocketSide { kServer, kClient };

struct SocketSettings {
  int linger_ms = 0;    // shutdown never waits for unsent messages
  int send_hwm = 1000;  // queued messages per peer before sends drop or time out
  int receive_hwm = 1000;
  int send_timeout_ms = 1000;      // a blocking send gives up after this (EAGAIN, not a hang)
  int64_t max_message_bytes = -1;  // ZMQ_MAXMSGSIZE: larger frames drop the connection
  int heartbeat_interval_ms = 0;   // ZMTP heartbeats (0 = off): detects dead TCP peers
  // SO_SNDBUF / SO_RCVBUF (0 = the OS default). A weights broadcast is ~150 KB; with Linux's
  // 128 KB default receive buffer it arrives in two turns of the receiver's I/O thread.
  int kernel_buffer_bytes = 0;
};

// Called on every new socket before bind/connect, so a security layer can set CURVE keys and
// a ZAP domain. Installed once at start-up, before any socket exists (not thread-safe).
using SocketSecurityHook = std::function<void(zmq::socket_t&, SocketSide)>;
void SetSocketSecurityHook(SocketSecurityHook hook);

// A socket with `settings` and the security hook applied. Throws zmq::error_t only on
// programming errors (an invalid option).
zmq::socket_t MakeSocket(zmq::context_t& context, zmq::socket_type type, SocketSide side,
                         const SocketSettings& settings);

// A message that sends `bytes` without copying them: libzmq holds a reference until the last
// peer's copy has gone out (the learner's weights broadcast, ~75 KB every iteration).
zmq::message_t SharedMessage(std::shared_ptr<const std::string> bytes);

// Binds tcp://host:port (port 0 = a free port the system picks) and returns the endpoint
// actually bound, read back from the socket. Throws zmq::error_t when the bind fails.
std::string BindTcp(zmq::socket_t& socket, const std::string& host, int port);

// zmq::poll that returns 0 instead of throwing when a signal interrupts it (EINTR), so a
// SIGINT/SIGTERM handler's stop flag is seen by the loop around it.
int Poll(zmq::pollitem_t* items, size_t count, std::chrono::milliseconds timeout);

// Sends one frame; false when it could not be queued (time-out, or a signal interrupted it).
bool SendFrame(zmq::socket_t& socket, zmq::const_buffer data, zmq::send_flags flags);

// The outcome of receiving one whole (multipart) message without blocking.
enum class ReceiveStatus { kNothing, kOk, kTooLarge, kTooManyFrames };

// Receives every frame of the next message into `frames` (cleared first) if one is waiting.
// A message whose frames together exceed `max_total_bytes`, or that has more than
// `max_frames` frames, is still drained from the socket (so the next message starts clean)
// but reported as too large, and its frames are released.
ReceiveStatus ReceiveMessage(zmq::socket_t& socket, size_t max_total_bytes, size_t max_frames,
                             std::vector<zmq::message_t>* frames);

}  // namespace dronerl
