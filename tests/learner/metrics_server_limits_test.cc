// The metrics server against hostile peers, over real loopback sockets: a request that never
// ends is cut off at the size limit, a client that never finishes its headers is closed at the
// request time-out, 300 idle connections do not keep a scrape from being answered, and what
// is not GET /metrics gets its status code. (The learner's RSS under an endless request line
// is measured on a real dronerl-learner by tests/system/metrics_flood_test.py.)
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include "learner/metrics_server.h"
#include "learner/prometheus_text.h"

namespace dronerl {
namespace {
using Clock = std::chrono::steady_clock;

int Connect(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return fd;
}

// Everything the server sends until it closes the connection, or until `limit` passes
// (then *closed stays false).
std::string ReadUntilClosed(int fd, std::chrono::milliseconds limit, bool* closed) {
  std::string got;
  *closed = false;
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (poll(&p, 1, static_cast<int>(std::max<int64_t>(left.count(), 1))) <= 0) continue;
    char buf[4096];
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) {
      *closed = true;
      break;
    }
    got.append(buf, static_cast<size_t>(n));
  }
  return got;
}

// One request on a fresh connection that asks to close; the whole response.
std::string Exchange(int port, const std::string& request) {
  const int fd = Connect(port);
  EXPECT_EQ(send(fd, request.data(), request.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(request.size()));
  bool closed = false;
  std::string response = ReadUntilClosed(fd, std::chrono::milliseconds(3000), &closed);
  EXPECT_TRUE(closed) << "not closed after: " << request;
  close(fd);
  return response;
}

std::string Body(const std::string& response) {
  const size_t at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

// The text with its one process figure (resident memory, read at each scrape) blanked.
std::string WithoutRss(std::string text) {
  const std::string name = "\ndronerl_process_resident_memory_bytes ";
  const size_t at = text.find(name);
  if (at != std::string::npos)
    text.erase(at + name.size(), text.find('\n', at + 1) - at - name.size());
  return text;
}

wire::StatusReport Report() {
  wire::StatusReport r;
  r.set_state("training");
  r.set_iteration(3);
  r.set_env_steps(640);
  return r;
}

TEST(MetricsServerLimits, AScrapeIsPrometheusTextAsBefore) {
  MetricsServer server("127.0.0.1", 0);
  server.Publish(Report());
  const std::string response =
      Exchange(server.port(), "GET /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(response.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << response;
  EXPECT_NE(response.find("\r\nContent-Type: text/plain; version=0.0.4; charset=utf-8\r\n"),
            std::string::npos)
      << response;
  const std::string body = Body(response);
  EXPECT_NE(response.find("\r\nContent-Length: " + std::to_string(body.size()) + "\r\n"),
            std::string::npos)
      << response;
  EXPECT_EQ(WithoutRss(body), WithoutRss(PrometheusText(Report(), ReadProcessFigures())));
}

TEST(MetricsServerLimits, KeepAliveServesSeveralScrapesOnOneConnection) {
  MetricsServer server("127.0.0.1", 0);
  const int fd = Connect(server.port());
  const std::string get = "GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n";
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(send(fd, get.data(), get.size(), MSG_NOSIGNAL), static_cast<ssize_t>(get.size()));
    bool closed = false;
    const std::string got = ReadUntilClosed(fd, std::chrono::milliseconds(300), &closed);
    EXPECT_FALSE(closed);
    EXPECT_EQ(got.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << got;
  }
  close(fd);
}

TEST(MetricsServerLimits, OtherRequestsGetTheirStatusCodes) {
  MetricsServer server("127.0.0.1", 0);
  const auto status_of = [&](const std::string& request) {
    return Exchange(server.port(), request).substr(0, 12);
  };
  EXPECT_EQ(status_of("GET /status HTTP/1.1\r\nConnection: close\r\n\r\n"), "HTTP/1.1 404");
  EXPECT_EQ(status_of("POST /metrics HTTP/1.1\r\nConnection: close\r\n\r\n"), "HTTP/1.1 405");
  EXPECT_EQ(status_of("GET /metrics HTTP/1.1\r\nContent-Length: 5\r\n\r\nhello"), "HTTP/1.1 413");
  EXPECT_EQ(status_of("\x16\x03\x01 not http at all\r\n\r\n"), "HTTP/1.1 400");
  EXPECT_EQ(status_of("GET /metrics HTTP/1.0\r\n\r\n"), "HTTP/1.1 200");  // 1.0 closes
}

TEST(MetricsServerLimits, AnEndlessRequestLineIsCutOffAtTheSizeLimit) {
  MetricsServer server("127.0.0.1", 0);
  const int fd = Connect(server.port());
  const std::string chunk = "GET /" + std::string(64 * 1024, 'a');
  const auto t0 = Clock::now();
  int64_t sent = 0;
  bool refused = false;
  while (Clock::now() - t0 < std::chrono::seconds(5)) {
    const ssize_t n = send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      poll(&p, 1, 50);
      continue;
    }
    if (n < 0) {  // EPIPE or ECONNRESET: the server closed it
      refused = true;
      break;
    }
    sent += n;
  }
  EXPECT_TRUE(refused) << "still open after " << sent << " bytes";
  EXPECT_LT(sent, 16 << 20);  // the socket buffers, not the server, held what it took
  close(fd);
  // And it serves the next scrape.
  EXPECT_EQ(Exchange(server.port(), "GET /metrics HTTP/1.0\r\n\r\n").substr(0, 12), "HTTP/1.1 200");
}

TEST(MetricsServerLimits, ASlowLorisIsClosedAtTheRequestTimeOut) {
  MetricsServer server("127.0.0.1", 0);
  const int fd = Connect(server.port());
  const std::string head = "GET /metrics HTTP/1.1\r\nX-Slow: ";
  ASSERT_GT(send(fd, head.data(), head.size(), MSG_NOSIGNAL), 0);
  const auto t0 = Clock::now();
  bool closed = false;
  std::string got;
  while (!closed && Clock::now() - t0 < std::chrono::seconds(8)) {
    if (send(fd, "a", 1, MSG_NOSIGNAL) < 0) break;  // one byte every 200 ms, never a CRLF
    got += ReadUntilClosed(fd, std::chrono::milliseconds(200), &closed);
  }
  const double after_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LT(after_s, 4.0) << "the slow client was held for " << after_s << " s";
  EXPECT_GT(after_s, 1.5);  // not before its 2 s
  EXPECT_EQ(got.substr(0, 12), "HTTP/1.1 408") << got;
  close(fd);
}

TEST(MetricsServerLimits, AScrapeIsAnsweredWhile300IdleConnectionsStayOpen) {
  MetricsServer server("127.0.0.1", 0);
  server.Publish(Report());
  std::vector<int> idle;
  idle.reserve(300);
  for (int i = 0; i < 300; ++i) idle.push_back(Connect(server.port()));
  const auto t0 = Clock::now();
  const std::string response =
      Exchange(server.port(), "GET /metrics HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(2));
  EXPECT_EQ(response.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << response.substr(0, 200);
  EXPECT_NE(Body(response).find("dronerl_env_steps_total 640\n"), std::string::npos);
  for (int fd : idle) close(fd);
}

TEST(MetricsServerLimits, AnIdleKeepAliveConnectionIsClosedAfterItsTimeOut) {
  MetricsServer server("127.0.0.1", 0);
  const int fd = Connect(server.port());
  const auto t0 = Clock::now();
  bool closed = false;
  (void)ReadUntilClosed(fd, std::chrono::milliseconds(8000), &closed);
  const double after_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(closed);
  EXPECT_GT(after_s, 4.5);
  EXPECT_LT(after_s, 7.0);
  close(fd);
}

}  // namespace
}  // namespace dronerl
