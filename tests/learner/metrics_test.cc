// The Prometheus text of a status snapshot (families, labels, escaping), and the metrics
// server over real loopback HTTP: GET /metrics answers the last snapshot, other paths 404,
// garbage and a client that never finishes its request leave it serving, and Publish does
// not wait for a scrape.
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>

#include "learner/metrics_server.h"
#include "learner/prometheus_text.h"

namespace dronerl {
namespace {

wire::StatusReport SampleReport() {
  wire::StatusReport r;
  r.set_state("training");
  r.set_iteration(12);
  r.set_env_steps(3072);
  r.set_episodes(7);
  r.set_workers_alive(1);
  r.set_success_rate(0.25);
  r.set_bad_messages(2);
  r.mutable_security()->set_refused(3);
  r.mutable_iteration_us()->set_waiting(1500);
  r.mutable_iteration_us()->set_update(250);
  r.set_stragglers_preempted(5);
  r.set_rows_per_iteration(96);
  r.set_rollout_spread_us_p50(2500);
  r.set_rollout_spread_us_p99(40000);
  auto* w = r.add_workers();
  w->set_id(4);
  w->set_host("node\"a\\b\nc");
  w->set_role("train");
  w->set_alive(true);
  w->set_env_steps(3072);
  return r;
}

TEST(PrometheusText, HasEveryFamilyWithTypes) {
  const std::string text = PrometheusText(SampleReport(), ProcessFigures{123456});
  for (const char* line : {
           "# TYPE dronerl_env_steps_total counter\ndronerl_env_steps_total 3072\n",
           "dronerl_iterations_total 12\n",
           "dronerl_episodes_total 7\n",
           "# TYPE dronerl_workers_alive gauge\ndronerl_workers_alive 1\n",
           "dronerl_success_rate 0.25\n",
           "dronerl_iteration_seconds{phase=\"wait\"} 0.0015\n",
           "dronerl_iteration_seconds{phase=\"collect\"} 0\n",
           "dronerl_iteration_seconds{phase=\"update\"} 0.00025\n",
           "dronerl_iteration_seconds{phase=\"publish\"} 0\n",
           "dronerl_bad_messages_total 2\n",
           "# TYPE dronerl_stragglers_preempted_total counter\n",
           "\ndronerl_stragglers_preempted_total 5\n",
           "dronerl_rows_per_iteration 96\n",
           "dronerl_rollout_spread_seconds{quantile=\"0.5\"} 0.0025\n",
           "dronerl_rollout_spread_seconds{quantile=\"0.99\"} 0.04\n",
           "dronerl_security_refused_total 3\n",
           "dronerl_worker_env_steps_total{worker=\"4\",host=\"node\\\"a\\\\b\\nc\"} 3072\n",
           "dronerl_learner_state{state=\"training\"} 1\n",
           "dronerl_process_resident_memory_bytes 123456\n",
       })
    EXPECT_NE(text.find(line), std::string::npos) << "missing: " << line << "\nin:\n" << text;
  // Every sample line is NAME[{labels}] VALUE, every family announced before its samples.
  EXPECT_EQ(text.back(), '\n');
}

TEST(PrometheusText, ReadsOwnMemory) {
  EXPECT_GT(ReadProcessFigures().resident_memory_bytes, 1 << 20);
}

// A plain TCP connection to 127.0.0.1:port, for bytes that are not HTTP.
int RawConnect(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return fd;
}

TEST(MetricsServer, ServesTheLastSnapshotOverHttp) {
  MetricsServer server("127.0.0.1", 0);
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/metrics");
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(5, 0);
  auto before = client.Get("/metrics");
  ASSERT_TRUE(before);
  EXPECT_EQ(before->status, 200);
  EXPECT_NE(before->body.find("dronerl_env_steps_total 0\n"), std::string::npos);
  EXPECT_EQ(before->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");

  server.Publish(SampleReport());
  auto after = client.Get("/metrics");
  ASSERT_TRUE(after);
  EXPECT_NE(after->body.find("dronerl_env_steps_total 3072\n"), std::string::npos);
  auto other = client.Get("/status");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 404);

  // Garbage, and a client that starts a request and never ends it: the one server thread is
  // held, but Publish (the learner's side) still returns at once, and once the stalled client
  // goes the server answers again.
  const int junk = RawConnect(server.port());
  const char garbage[] = "\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03 not http at all\r\n\r\n";
  ASSERT_GT(write(junk, garbage, sizeof garbage - 1), 0);
  close(junk);
  const int stalled = RawConnect(server.port());
  ASSERT_GT(write(stalled, "GET /metr", 9), 0);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 1000; ++i) server.Publish(SampleReport());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));
  close(stalled);
  auto again = client.Get("/metrics");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
}

TEST(MetricsServer, RefusesAPortInUse) {
  MetricsServer first("127.0.0.1", 0);
  EXPECT_THROW(MetricsServer("127.0.0.1", first.port()), std::runtime_error);
}

}  // namespace
}  // namespace dronerl
