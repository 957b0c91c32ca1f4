// ZmtpFrameGuard: one poll() loop over the listener and each connection's two sockets, with
// bounded buffers in both directions (a full buffer stops reading the side that fills it).
#include "common/net/zmtp_frame_guard.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <list>
#include <stdexcept>
#include <vector>

namespace dronerl {
namespace {

constexpr size_t kBufferBytes = 256 << 10;  // per direction and connection
constexpr size_t kReadBytes = 64 << 10;
constexpr int kMaxLoggedCuts = 16;  // then one line per power of two

void SetNonBlocking(int fd) {
  (void)fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}

std::string EndpointOf(int fd) {
  sockaddr_storage address{};
  socklen_t length = sizeof(address);
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return "";
  std::array<char, INET6_ADDRSTRLEN> text{};
  if (address.ss_family == AF_INET6) {
    const auto* a6 = reinterpret_cast<const sockaddr_in6*>(&address);
    inet_ntop(AF_INET6, &a6->sin6_addr, text.data(), text.size());
    return "tcp://[" + std::string(text.data()) + "]:" + std::to_string(ntohs(a6->sin6_port));
  }
  const auto* a4 = reinterpret_cast<const sockaddr_in*>(&address);
  inet_ntop(AF_INET, &a4->sin_addr, text.data(), text.size());
  return "tcp://" + std::string(text.data()) + ":" + std::to_string(ntohs(a4->sin_port));
}

// One peer's connection and its twin on the inner endpoint.
struct Connection {
  int peer = -1;
  int inner = -1;
  std::string to_inner;  // read from the peer, metered, not yet written inwards
  std::string to_peer;   // read from the socket, not yet written to the peer
  bool peer_done = false;
  bool inner_done = false;
  ZmtpInboundMeter meter;
  explicit Connection(const ZmtpFrameLimits& limits) : meter(limits) {}
};

// Writes what `fd` takes now; false on an error other than "try again".
bool Flush(int fd, std::string& buffer) {
  while (!buffer.empty()) {
    const ssize_t n = send(fd, buffer.data(), buffer.size(), MSG_NOSIGNAL);
    if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
    buffer.erase(0, static_cast<size_t>(n));
  }
  return true;
}

// Reads what `fd` has, up to the buffer's room; false on EOF or an error.
bool Fill(int fd, std::string& chunk) {
  chunk.resize(kReadBytes);
  const ssize_t n = recv(fd, chunk.data(), chunk.size(), 0);
  if (n < 0) {
    chunk.clear();
    return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
  }
  chunk.resize(static_cast<size_t>(n));
  return n > 0;
}

// Removes what a guard of `name` killed before its destructor ran (SIGKILL, a crash) left in
// /tmp: a directory of this user, older than a minute (a guard starting now may not have bound
// yet), whose socket nobody listens on any more.
void RemoveStaleEndpoints(const std::string& name) {
  namespace fs = std::filesystem;
  const std::string prefix = "dronerl-" + name + "-";
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator("/tmp", error)) {
    const std::string dir = entry.path().string();
    if (entry.path().filename().string().rfind(prefix, 0) != 0) continue;
    struct stat info {};
    if (lstat(dir.c_str(), &info) != 0 || !S_ISDIR(info.st_mode) || info.st_uid != getuid() ||
        info.st_mtime > time(nullptr) - 60)
      continue;
    const std::string path = dir + "/socket";
    const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
    const bool listening =
        probe >= 0 && connect(probe, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
    if (probe >= 0) close(probe);
    if (listening) continue;
    (void)unlink(path.c_str());
    (void)rmdir(dir.c_str());
  }
}

}  // namespace

ZmtpFrameGuard::ZmtpFrameGuard(std::string name, const std::string& host, int port,
                               const ZmtpFrameLimits& limits, int max_connections)
    : name_(std::move(name)), limits_(limits), max_connections_(max_connections) {
  std::string bind_host = host;
  if (bind_host.size() > 2 && bind_host.front() == '[' && bind_host.back() == ']')
    bind_host = bind_host.substr(1, bind_host.size() - 2);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  const int error = getaddrinfo(bind_host == "*" ? "0.0.0.0" : bind_host.c_str(), service.c_str(),
                                &hints, &found);
  if (error != 0)
    throw std::runtime_error(name_ + ": cannot resolve " + host + ": " + gai_strerror(error));
  listen_fd_ = socket(found->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  (void)setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  const bool bound = listen_fd_ >= 0 && bind(listen_fd_, found->ai_addr, found->ai_addrlen) == 0 &&
                     listen(listen_fd_, 128) == 0;
  freeaddrinfo(found);
  if (!bound) {
    const std::string why = std::strerror(errno);
    if (listen_fd_ >= 0) close(listen_fd_);
    throw std::runtime_error(name_ + ": cannot bind tcp://" + host + ":" + service + ": " + why);
  }
  SetNonBlocking(listen_fd_);
  endpoint_ = EndpointOf(listen_fd_);

  RemoveStaleEndpoints(name_);
  std::string dir_template = "/tmp/dronerl-" + name_ + "-XXXXXX";
  if (mkdtemp(dir_template.data()) == nullptr) {
    close(listen_fd_);
    throw std::runtime_error(name_ + ": cannot make a directory in /tmp: " + strerror(errno));
  }
  dir_ = dir_template;  // mkdtemp makes it 0700
  inner_path_ = dir_ + "/socket";
  inner_endpoint_ = "ipc://" + inner_path_;
  if (pipe2(wake_fds_, O_CLOEXEC | O_NONBLOCK) != 0) {
    close(listen_fd_);
    throw std::runtime_error(name_ + ": pipe2: " + std::string(strerror(errno)));
  }
  thread_ = std::thread([this] { Run(); });
}

ZmtpFrameGuard::~ZmtpFrameGuard() {
  const char stop = 1;
  (void)write(wake_fds_[1], &stop, 1);
  if (thread_.joinable()) thread_.join();
  close(listen_fd_);
  close(wake_fds_[0]);
  close(wake_fds_[1]);
  (void)unlink(inner_path_.c_str());
  (void)rmdir(dir_.c_str());
}

void ZmtpFrameGuard::Run() {
  std::list<Connection> connections;
  std::vector<pollfd> fds;
  std::vector<Connection*> owners;  // fds[i] for i >= 2 belongs to owners[(i - 2) / 2]
  std::string chunk;
  auto close_connection = [](Connection& c) {
    if (c.peer >= 0) close(c.peer);
    if (c.inner >= 0) close(c.inner);
    c.peer = c.inner = -1;
  };
  for (;;) {
    fds.assign({{wake_fds_[0], POLLIN, 0}, {listen_fd_, POLLIN, 0}});
    owners.clear();
    for (Connection& c : connections) {
      short peer_events = 0, inner_events = 0;
      if (!c.peer_done && c.to_inner.size() < kBufferBytes) peer_events |= POLLIN;
      if (!c.to_peer.empty()) peer_events |= POLLOUT;
      if (!c.inner_done && c.to_peer.size() < kBufferBytes) inner_events |= POLLIN;
      if (!c.to_inner.empty()) inner_events |= POLLOUT;
      // A side that has ended is polled no more (its hang-up would wake poll at once).
      fds.push_back({c.peer_done ? -1 : c.peer, peer_events, 0});
      fds.push_back({c.inner_done ? -1 : c.inner, inner_events, 0});
      owners.push_back(&c);
    }
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      spdlog::error("{} guard: poll failed: {}", name_, strerror(errno));
      break;
    }
    if (fds[0].revents != 0) break;  // the destructor asks us to stop
    for (size_t i = 0; i < owners.size(); ++i) {
      Connection& c = *owners[i];
      const short peer_events = fds[2 + 2 * i].revents;
      const short inner_events = fds[3 + 2 * i].revents;
      bool ok = true;
      if ((peer_events & (POLLIN | POLLHUP | POLLERR)) != 0 && !c.peer_done) {
        if (!Fill(c.peer, chunk)) {
          c.peer_done = true;  // what is still on its way to the peer has nowhere to go
          c.to_peer.clear();
        } else if (!chunk.empty()) {
          const std::string failure = c.meter.Feed(chunk);
          if (!failure.empty()) {
            const uint64_t cut = ++cut_;
            if (cut <= kMaxLoggedCuts || (cut & (cut - 1)) == 0)
              spdlog::warn("{} socket: a peer's connection closed: {} ({} so far)", name_, failure,
                           cut);
            ok = false;
          } else {
            c.to_inner += chunk;
          }
        }
      }
      if (ok && (inner_events & (POLLIN | POLLHUP | POLLERR)) != 0 && !c.inner_done) {
        if (!Fill(c.inner, chunk)) {
          c.inner_done = true;
          c.to_inner.clear();
        } else {
          c.to_peer += chunk;
        }
      }
      ok = ok && (c.inner_done || Flush(c.inner, c.to_inner)) &&
           (c.peer_done || Flush(c.peer, c.to_peer));
      // One side has ended: what it sent goes out, then both close.
      if (c.peer_done && c.to_inner.empty()) ok = false;
      if (c.inner_done && c.to_peer.empty()) ok = false;
      if (!ok) close_connection(c);
    }
    connections.remove_if([](const Connection& c) { return c.peer < 0; });
    if ((fds[1].revents & POLLIN) != 0) {
      for (;;) {
        const int peer = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (peer < 0) break;
        if (static_cast<int>(connections.size()) >= max_connections_) {
          ++refused_;
          close(peer);
          continue;
        }
        const int inner = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_un address{};
        address.sun_family = AF_UNIX;
        std::strncpy(address.sun_path, inner_path_.c_str(), sizeof(address.sun_path) - 1);
        if (inner < 0 ||
            connect(inner, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
          if (inner >= 0) close(inner);
          close(peer);  // the socket is not bound yet (or is gone): the peer reconnects
          continue;
        }
        SetNonBlocking(inner);
        // As libzmq does on its TCP sockets: a reply of a few small writes must not wait
        // for the peer's delayed ACK (Nagle's algorithm: 40 ms on Linux).
        const int one = 1;
        (void)setsockopt(peer, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
        connections.emplace_back(limits_);
        connections.back().peer = peer;
        connections.back().inner = inner;
      }
    }
  }
  for (Connection& c : connections) close_connection(c);
}

std::unique_ptr<ZmtpFrameGuard> BindBehindGuard(zmq::socket_t& socket, std::string name,
                                                const std::string& host, int port,
                                                const ZmtpFrameLimits& limits,
                                                std::string* endpoint) {
  auto guard = std::make_unique<ZmtpFrameGuard>(std::move(name), host, port, limits);
  socket.bind(guard->inner_endpoint());
  *endpoint = guard->endpoint();
  return guard;
}

}  // namespace dronerl
