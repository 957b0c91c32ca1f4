// MetricsServer: a small poll(2) HTTP/1.1 server of its own that serves GET /metrics and the
// dashboard's routes (the table in Route()), with every limit a peer from outside could push
// on.
//
// Why not Debian 12's cpp-httplib (0.11.4), which served it until 2026-12: it is a shared
// library, so its CPPHTTPLIB_* limits are compiled in and a macro set here changes nothing;
// its request-line reader appends to a std::string until it sees '\n' and checks
// CPPHTTPLIB_REQUEST_URI_MAX_LENGTH only afterwards, and its read time-out is per recv(),
// so a peer that keeps sending is never cut off. Measured on the httplib build (2026-12-18,
// a loaded 2-core machine, tests/system/metrics_flood_test.py): an endless request line in
// 64 KiB writes raised a real dronerl-learner's RSS from 17 to 1037 MiB in 20 s (599 MiB
// taken) and the connection stayed open; with 300 idle connections open a scrape got no
// answer in 5 s: each connection holds the one pool thread for its read time-out, and more
// threads would only divide that. In MetricsServerLimits a slow-loris client was held 8 s (the
// whole test). This server: cut off after 64 KiB sent, RSS 13 -> 13 MiB, the scrape beside
// 300 idle connections answered in 1 ms.
//
// Here one thread multiplexes every connection, so an idle or slow peer costs a table entry,
// never the thread. Limits:
//   - a request head (request line and headers) of at most kMaxRequestBytes; no bodies (413);
//   - kRequestTimeout to send a whole request once its first byte came (408), kIdleTimeout
//     between requests on a keep-alive connection, kWriteTimeout to take a response;
//   - kMaxConnections open at once: a new one past it drops the connection idle longest, and
//     is refused with 503 when none is idle.
// Memory is bounded by kMaxConnections x (kMaxRequestBytes + one response); the largest
// response is a kMaxRunFileChunk piece of metrics.csv (the page fetches a long run's file in
// pieces, `?from=BYTE`, and then only its new rows).
#include "learner/metrics_server.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <list>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <vector>

#include "learner/dashboard_assets.h"
#include "learner/http_request.h"
#include "learner/prometheus_text.h"
#include "learner/run_file_chunk.h"
#include "learner/status_builder.h"

namespace dronerl {
namespace {
using Clock = std::chrono::steady_clock;

constexpr size_t kMaxRequestBytes = 8 * 1024;
constexpr auto kRequestTimeout = std::chrono::seconds(2);
constexpr auto kIdleTimeout = std::chrono::seconds(5);
constexpr auto kWriteTimeout = std::chrono::seconds(2);
constexpr size_t kMaxConnections = 64;
constexpr const char* kPrometheusType = "text/plain; version=0.0.4; charset=utf-8";
constexpr size_t kMaxRunFileChunk = 1024 * 1024;  // one /metrics.csv or /config.yaml answer
// The page's scripts come only from this server and nothing it shows is parsed as HTML; the
// policy makes a planted <script> inert even if a renderer slipped.
constexpr const char* kPageHeaders =
    "Content-Security-Policy: default-src 'self'; script-src 'self'; style-src 'self'; "
    "img-src 'self' data:; object-src 'none'; base-uri 'none'; frame-ancestors 'none'\r\n"
    "X-Content-Type-Options: nosniff\r\n";
constexpr const char* kLiveHeaders =
    "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n";

// "from=123" -> 123; -1 when the query names no valid offset ("" is 0).
int64_t OffsetFromQuery(const std::string& query) {
  if (query.empty()) return 0;
  if (query.rfind("from=", 0) != 0 || query.size() == 5 || query.size() > 5 + 18) return -1;
  int64_t offset = 0;
  for (size_t i = 5; i < query.size(); ++i) {
    if (query[i] < '0' || query[i] > '9') return -1;
    offset = offset * 10 + (query[i] - '0');
  }
  return offset;
}

struct Connection {
  int fd = -1;
  std::string in;   // received bytes of requests not yet answered
  std::string out;  // the response being sent
  size_t sent = 0;
  bool close_after_send = false;
  Clock::time_point deadline;  // idle close, request time-out or write time-out
  bool idle() const { return in.empty() && out.empty(); }
};

// A listening socket on host:port (port 0: a free one), or -1.
int Listen(const std::string& host, int port, int* bound_port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) return -1;
  int fd = -1;
  for (addrinfo* a = found; a != nullptr && fd < 0; a = a->ai_next) {
    fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR for a quick restart; never SO_REUSEPORT, which would let a second learner
    // share the port silently.
    const int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (bind(fd, a->ai_addr, a->ai_addrlen) != 0 || listen(fd, SOMAXCONN) != 0) {
      close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(found);
  if (fd < 0) return -1;
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  *bound_port = ntohs(addr.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port
                                                 : reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  return fd;
}

}  // namespace

struct MetricsServer::Impl {
  int listen_fd = -1;
  int wake_fd = -1;  // an eventfd the destructor writes to end the loop
  std::thread thread;
  std::mutex mutex;
  wire::StatusReport snapshot;
  std::string url;
  int port = 0;
  std::string run_dir;
  std::list<Connection> connections;
  // After accept() fails for want of descriptors (EMFILE), the listening socket stays
  // readable: it is left out of poll() a while instead of spinning.
  Clock::time_point accept_paused_until;

  void Serve();
  void Accept(Clock::time_point now);
  void Receive(Connection& c, Clock::time_point now);
  void Answer(Connection& c, Clock::time_point now);
  bool AnswerOne(Connection& c, Clock::time_point now);
  void Send(Connection& c, Clock::time_point now);
  void Respond(Connection& c, const std::string& response, bool keep_alive, Clock::time_point now);
  std::string Route(const HttpRequestHead& head);
  std::string PrometheusAnswer(const HttpRequestHead& head);
  std::string StatusAnswer(const HttpRequestHead& head);
  std::string MetricsCsvAnswer(const HttpRequestHead& head);
  std::string ConfigAnswer(const HttpRequestHead& head);
  std::string RunFile(const std::string& name, const HttpRequestHead& head);
  std::string Render();
  std::string StatusJson();
};

std::string MetricsServer::Impl::Render() {
  wire::StatusReport report;
  {
    std::lock_guard<std::mutex> lock(mutex);
    report = snapshot;
  }
  return PrometheusText(report, ReadProcessFigures());
}

std::string MetricsServer::Impl::StatusJson() {
  wire::StatusReport report;
  {
    std::lock_guard<std::mutex> lock(mutex);
    report = snapshot;
  }
  return StatusReportJson(report);
}

// A piece of RUN_DIR/name: whole lines from `?from=BYTE`, at most kMaxRunFileChunk, with
// X-Next-Offset (where the next piece starts) and X-File-Size; 404 before the file exists.
std::string MetricsServer::Impl::RunFile(const std::string& name, const HttpRequestHead& head) {
  if (run_dir.empty())
    return HttpResponse(404, "text/plain", "no run directory\n", head.keep_alive);
  const int64_t from = OffsetFromQuery(head.query);
  if (from < 0) return HttpResponse(400, "text/plain", "query: from=BYTE\n", head.keep_alive);
  RunFileChunk chunk;
  const Status read = ReadRunFileChunk(run_dir + "/" + name, from, kMaxRunFileChunk, &chunk);
  if (!read.ok())
    return HttpResponse(read.code() == Status::Code::kNotFound ? 404 : 503, "text/plain",
                        read.message() + "\n", head.keep_alive, kLiveHeaders);
  return HttpResponse(
      200, name == "metrics.csv" ? "text/csv; charset=utf-8" : "text/plain; charset=utf-8",
      chunk.text, head.keep_alive,
      std::string(kLiveHeaders) + "X-Next-Offset: " + std::to_string(chunk.next_offset) +
          "\r\nX-File-Size: " + std::to_string(chunk.file_size) + "\r\n");
}

// The route table: the path picks the answer, and a path that is neither here nor one of the
// page's files is 404 whatever the method. Only GET.
std::string MetricsServer::Impl::Route(const HttpRequestHead& head) {
  struct Entry {
    std::string_view path;
    std::string (Impl::*answer)(const HttpRequestHead& head);
  };
  static constexpr Entry kRoutes[] = {
      {"/metrics", &Impl::PrometheusAnswer},
      {"/status.json", &Impl::StatusAnswer},
      {"/metrics.csv", &Impl::MetricsCsvAnswer},
      {"/config.yaml", &Impl::ConfigAnswer},
  };
  const Entry* route = nullptr;
  for (const Entry& entry : kRoutes)
    if (entry.path == head.path) route = &entry;
  const DashboardAsset* asset = route != nullptr ? nullptr : FindDashboardAsset(head.path);
  if (route == nullptr && asset == nullptr)
    return HttpResponse(404, "text/plain",
                        "not here: /metrics, /, /status.json, /metrics.csv, /config.yaml\n",
                        head.keep_alive);
  if (head.method != "GET")
    return HttpResponse(405, "text/plain", "only GET\n", head.keep_alive, "Allow: GET\r\n");
  if (route != nullptr) return (this->*route->answer)(head);
  return HttpResponse(200, DashboardContentType(asset->path), std::string(asset->body),
                      head.keep_alive, kPageHeaders);
}

std::string MetricsServer::Impl::PrometheusAnswer(const HttpRequestHead& head) {
  return HttpResponse(200, kPrometheusType, Render(), head.keep_alive);
}

std::string MetricsServer::Impl::StatusAnswer(const HttpRequestHead& head) {
  return HttpResponse(200, "application/json", StatusJson(), head.keep_alive, kLiveHeaders);
}

std::string MetricsServer::Impl::MetricsCsvAnswer(const HttpRequestHead& head) {
  return RunFile("metrics.csv", head);
}

std::string MetricsServer::Impl::ConfigAnswer(const HttpRequestHead& head) {
  return RunFile("config.yaml", head);
}

void MetricsServer::Impl::Respond(Connection& c, const std::string& response, bool keep_alive,
                                  Clock::time_point now) {
  c.out = response;
  c.sent = 0;
  c.close_after_send = !keep_alive;
  c.deadline = now + kWriteTimeout;
  Send(c, now);
}

// Answers the complete requests in c.in, one at a time: a pipelined request waits until the
// response before it is sent.
void MetricsServer::Impl::Answer(Connection& c, Clock::time_point now) {
  while (c.fd >= 0 && c.out.empty() && AnswerOne(c, now)) {
  }
}

// Answers the first request in c.in; false when it is not complete yet.
bool MetricsServer::Impl::AnswerOne(Connection& c, Clock::time_point now) {
  const size_t end = c.in.find("\r\n\r\n");
  if (end == std::string::npos || end + 4 > kMaxRequestBytes) {
    if (c.in.size() < kMaxRequestBytes) return false;
    Respond(c, HttpResponse(413, "text/plain", "request head over 8 KiB\n", false), false, now);
    return true;
  }
  const HttpRequestHead head = ParseRequestHead(std::string_view(c.in).substr(0, end));
  c.in.erase(0, end + 4);
  if (!head.ok) {
    Respond(c, HttpResponse(400, "text/plain", "bad request\n", false), false, now);
  } else if (head.has_body) {  // the body would follow unread: the connection cannot go on
    Respond(c, HttpResponse(413, "text/plain", "no request bodies\n", false), false, now);
  } else {
    Respond(c, Route(head), head.keep_alive, now);
  }
  return true;
}

void MetricsServer::Impl::Send(Connection& c, Clock::time_point now) {
  while (c.sent < c.out.size()) {
    const ssize_t n = send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;  // POLLOUT resumes it
    if (n < 0) {
      c.close_after_send = true;
      c.sent = c.out.size();
      break;
    }
    c.sent += static_cast<size_t>(n);
  }
  c.out.clear();
  c.sent = 0;
  if (c.close_after_send) {
    close(c.fd);
    c.fd = -1;
    return;
  }
  c.deadline = now + (c.in.empty() ? kIdleTimeout : kRequestTimeout);
}

void MetricsServer::Impl::Receive(Connection& c, Clock::time_point now) {
  // Reads no further than the limit: past it the request is refused whatever follows.
  while (c.fd >= 0 && c.out.empty() && c.in.size() < kMaxRequestBytes) {
    char buf[4096];
    const size_t room = std::min(sizeof buf, kMaxRequestBytes - c.in.size());
    const ssize_t n = recv(c.fd, buf, room, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n <= 0) {  // the peer closed, or an error
      close(c.fd);
      c.fd = -1;
      return;
    }
    if (c.in.empty()) c.deadline = now + kRequestTimeout;  // a request starts: its 2 s run
    c.in.append(buf, static_cast<size_t>(n));
    Answer(c, now);
  }
  if (c.fd >= 0 && c.out.empty()) Answer(c, now);  // at the limit: 413
}

void MetricsServer::Impl::Accept(Clock::time_point now) {
  for (;;) {
    const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR &&
        errno != ECONNABORTED)
      accept_paused_until = now + std::chrono::milliseconds(100);  // EMFILE and the like
    if (fd < 0) return;
    if (connections.size() >= kMaxConnections) {
      auto oldest = connections.end();
      for (auto it = connections.begin(); it != connections.end(); ++it)
        if (it->idle() && (oldest == connections.end() || it->deadline < oldest->deadline))
          oldest = it;
      if (oldest == connections.end()) {
        const std::string busy = HttpResponse(503, "text/plain", "too many connections\n", false);
        (void)send(fd, busy.data(), busy.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        close(fd);
        continue;
      }
      close(oldest->fd);
      connections.erase(oldest);
    }
    Connection c;
    c.fd = fd;
    c.deadline = now + kIdleTimeout;
    connections.push_back(std::move(c));
  }
}

void MetricsServer::Impl::Serve() {
  std::vector<pollfd> fds;
  std::vector<Connection*> polled;
  for (;;) {
    const bool paused = Clock::now() < accept_paused_until;
    fds.assign({{wake_fd, POLLIN, 0}, {paused ? -1 : listen_fd, POLLIN, 0}});
    polled.clear();
    Clock::time_point next = paused ? accept_paused_until : Clock::time_point::max();
    for (Connection& c : connections) {
      fds.push_back({c.fd, static_cast<short>(c.out.empty() ? POLLIN : POLLOUT), 0});
      polled.push_back(&c);
      next = std::min(next, c.deadline);
    }
    int timeout_ms = -1;
    if (next != Clock::time_point::max())
      timeout_ms = static_cast<int>(std::max<int64_t>(
          0,
          std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()).count() + 1));
    if (poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) break;
    if (fds[0].revents != 0) break;  // the destructor
    const Clock::time_point now = Clock::now();
    for (size_t i = 0; i < polled.size(); ++i) {
      Connection& c = *polled[i];
      if (fds[i + 2].revents == 0 || c.fd < 0) continue;
      if (!c.out.empty()) {
        Send(c, now);
        Answer(c, now);  // a pipelined request already received
      } else {
        Receive(c, now);
      }
    }
    for (Connection& c : connections) {
      if (c.fd < 0 || now < c.deadline) continue;
      if (c.out.empty() && !c.in.empty()) {  // a request not finished in time
        const std::string late = HttpResponse(408, "text/plain", "request too slow\n", false);
        (void)send(c.fd, late.data(), late.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      }
      close(c.fd);
      c.fd = -1;
    }
    connections.remove_if([](const Connection& c) { return c.fd < 0; });
    if (fds[1].revents != 0) Accept(now);
  }
  for (Connection& c : connections)
    if (c.fd >= 0) close(c.fd);
  connections.clear();
}

MetricsServer::MetricsServer(const std::string& host, int port, std::string run_dir)
    : impl_(std::make_unique<Impl>()) {
  impl_->run_dir = std::move(run_dir);
  impl_->listen_fd = Listen(host, port, &impl_->port);
  if (impl_->listen_fd < 0)
    throw std::runtime_error("metrics: cannot bind http://" + host + ":" + std::to_string(port));
  impl_->wake_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (impl_->wake_fd < 0) {
    close(impl_->listen_fd);
    throw std::runtime_error("metrics: cannot create an eventfd");
  }
  impl_->url = "http://" + host + ":" + std::to_string(impl_->port) + "/metrics";
  // The socket listens already: connections made before the thread runs wait in the backlog.
  impl_->thread = std::thread([this] { impl_->Serve(); });
}

MetricsServer::~MetricsServer() {
  const uint64_t one = 1;
  (void)write(impl_->wake_fd, &one, sizeof one);
  if (impl_->thread.joinable()) impl_->thread.join();
  close(impl_->wake_fd);
  close(impl_->listen_fd);
}

const std::string& MetricsServer::url() const {
  return impl_->url;
}

int MetricsServer::port() const {
  return impl_->port;
}

void MetricsServer::Publish(const wire::StatusReport& report) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->snapshot = report;
}

}  // namespace dronerl
