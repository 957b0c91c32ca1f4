// Issue 25's outside probes 4, 5 and 6 and the protocol mismatch, against a real
// dronerl-learner on loopback with a real worker beside it, each peer written from
// proto/wire.proto alone (bench/wire_peers.h, or a DEALER here):
//   4. a flood of small EvalJobs is refused at once, bounded, and the learner stays responsive;
//   5. a peer with role "any" that takes the periodic check's tasks and never answers loses
//      them at eval.background_task_timeout_s, lags for tasks, and training goes on;
//   6. a train peer that says hello again and again (a new connection each time) keeps one
//      record and never holds the barrier up;
//   an envelope of another protocol version is answered with a Reject naming both versions,
//   and the status shows the peer's bad messages with the last reason.
// Each prints its figures as one JSON line (they are not the bars: see bench outside-peers).
#include <chrono>
#include <cstdio>
#include <thread>

#include "bench/wire_peers.h"
#include "common/app/config.h"
#include "tests/system/dist_harness.h"

namespace dronerl::testing {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Iterations per second over `seconds`, from the status.
double IterationRate(const LocalCluster& cluster, double seconds) {
  const auto t0 = Clock::now();
  const uint32_t before = cluster.Status().iteration();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  return (cluster.Status().iteration() - before) / Seconds(t0);
}

const wire::WorkerStatus* PeerRow(const wire::StatusReport& s) {
  for (const auto& w : s.workers())
    if (w.host() == "wire-peer") return &w;
  return nullptr;
}

class Dealer {
 public:
  explicit Dealer(const std::string& endpoint) : socket_(context_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.set(zmq::sockopt::rcvhwm, 0);
    socket_.connect(endpoint);
  }
  bool Send(const std::string& bytes) {
    return socket_.send(zmq::buffer(bytes), zmq::send_flags::dontwait).has_value();
  }
  // Every envelope waiting, decoded (those that do not parse are skipped).
  std::vector<wire::Envelope> Drain(int wait_ms = 0) {
    std::vector<wire::Envelope> out;
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (wait_ms > 0) zmq::poll(&item, 1, std::chrono::milliseconds(wait_ms));
    zmq::message_t frame;
    while (socket_.recv(frame, zmq::recv_flags::dontwait)) {
      wire::Envelope e;
      if (e.ParseFromArray(frame.data(), static_cast<int>(frame.size()))) out.push_back(e);
    }
    return out;
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

TEST(OutsidePeers, AFloodOfEvalJobsIsRefusedAtOnceAndTheLearnerStaysResponsive) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 20; }, 20000))
      << cluster.LearnerLog();
  const double rss_before = cluster.Status().rss_mib();
  const uint32_t iteration_before = cluster.Status().iteration();
  wire::Envelope job;
  job.mutable_eval_job()->set_agent("policy");  // the learner's current weights, 1 route
  job.mutable_eval_job()->set_route_set("train");
  job.mutable_eval_job()->add_route_ids(0);
  const std::string bytes = EncodeEnvelope(job);
  Dealer client(cluster.control());
  constexpr int kJobs = 20000;
  int refused = 0, sent = 0;
  double status_ms_max = 0, rss_peak = rss_before;
  const auto t0 = Clock::now();
  while (sent < kJobs) {
    for (int i = 0; i < 200 && sent < kJobs; ++i) sent += client.Send(bytes);
    for (const auto& e : client.Drain(5)) refused += !e.eval_job_result().error().empty();
    const auto q = Clock::now();
    const auto s = cluster.Status(2000);
    status_ms_max = std::max(status_ms_max, 1000 * Seconds(q));
    rss_peak = std::max(rss_peak, s.rss_mib());
  }
  // The learner has taken every job in (its count), and the replies have come back.
  ASSERT_TRUE(WaitFor(
      [&] {
        for (const auto& e : client.Drain()) refused += !e.eval_job_result().error().empty();
        return cluster.Status().eval_jobs_refused() >= sent - 4 && refused >= sent - 4;
      },
      15000))
      << "refused replies " << refused << ", the learner counts "
      << cluster.Status().eval_jobs_refused();
  const double flood_s = Seconds(t0);
  const auto after = cluster.Status();
  std::printf(
      "{\"probe\": 4, \"jobs_sent\": %d, \"refused_replies\": %d, \"jobs_held\": %u, "
      "\"status_ms_max\": %.1f, \"rss_growth_mib\": %.1f, \"iterations_during\": %u, "
      "\"flood_s\": %.2f}\n",
      sent, refused, after.eval_jobs_held(), status_ms_max, rss_peak - rss_before,
      after.iteration() - iteration_before, flood_s);
  EXPECT_EQ(sent, kJobs);
  EXPECT_GE(refused, sent - 4) << "jobs beyond eval.max_jobs_per_client are answered at once";
  EXPECT_LE(after.eval_jobs_held(), 4u);
  EXPECT_GE(after.eval_jobs_refused(), static_cast<double>(sent - 4));
  EXPECT_LE(rss_peak - rss_before, 64.0);
  EXPECT_GT(after.iteration(), iteration_before + 20) << "training stalled under the flood";
  EXPECT_LT(status_ms_max, 1000.0);  // the bar (20 ms) is measured by bench outside-peers
}

TEST(OutsidePeers, ATaskHoarderLosesItsTasksAndTrainingGoesOnThroughEveryCheck) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.insert(sets.end(), {"eval.every_iters=20", "eval.routes_during_training=40",
                           "eval.background_task_timeout_s=2"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 60; }, 30000))
      << cluster.LearnerLog();
  const int n_steps = LoadConfig(ConfigPath("smoke.yaml")).a2c.n_steps;
  WirePeer hoarder(cluster.control(), PeerMode::kTaskHoarder, 2, n_steps);
  ASSERT_TRUE(WaitFor([&] { return hoarder.tasks_seen() > 0; }, 20000)) << cluster.LearnerLog();
  const uint32_t at_first_task = cluster.Status().iteration();
  const double rate = IterationRate(cluster, 8.0);
  const auto s = cluster.Status();
  const auto* peer = PeerRow(s);
  ASSERT_NE(peer, nullptr);
  std::printf(
      "{\"probe\": 5, \"iterations_per_s_after_first_task\": %.1f, \"tasks_seen\": %lld, "
      "\"tasks_expired\": %u, \"task_lagging\": %s}\n",
      rate, static_cast<long long>(hoarder.tasks_seen()), peer->tasks_expired(),
      peer->task_lagging() ? "true" : "false");
  EXPECT_GT(s.iteration(), at_first_task + 100) << "training stopped behind a check\n"
                                                << cluster.LearnerLog();
  EXPECT_GE(peer->tasks_expired(), 1u);
  EXPECT_TRUE(peer->task_lagging());
  EXPECT_LE(hoarder.tasks_seen(), 2) << "a peer lagging for tasks was given more";
}

TEST(OutsidePeers, APeerSayingHelloAgainOnNewConnectionsKeepsOneRecordAndCostsNothing) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());  // barrier time-out 1 s
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 20; }, 20000))
      << cluster.LearnerLog();
  const double without = IterationRate(cluster, 3.0);
  const int n_steps = LoadConfig(ConfigPath("smoke.yaml")).a2c.n_steps;
  WirePeer rehello(cluster.control(), PeerMode::kRehello, 2, n_steps, 12, 100,
                   /*rehello_ms=*/1500, /*reconnect=*/true);
  const double with = IterationRate(cluster, 6.0);
  const auto s = cluster.Status();
  const auto* peer = PeerRow(s);
  ASSERT_NE(peer, nullptr);
  std::printf(
      "{\"probe\": 6, \"iterations_per_s_without\": %.1f, \"iterations_per_s_with\": %.1f, "
      "\"ratio\": %.2f, \"hellos_sent\": %lld, \"hellos_kept\": %u, \"records\": %d}\n",
      without, with, with / without, static_cast<long long>(rehello.hellos_sent()), peer->hellos(),
      s.workers_size());
  EXPECT_EQ(s.workers_size(), 2) << "a repeated hello made a new record";
  EXPECT_GE(peer->hellos(), 3u);
  EXPECT_EQ(peer->barriers_missed(), 0u) << "the barrier waited for a peer that never delivered";
  EXPECT_GT(with, 0.5 * without);
}

TEST(OutsidePeers, AnotherProtocolVersionIsAnsweredWithBothVersionsAndShownPerPeer) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());
  Dealer peer(cluster.control());
  wire::Envelope old;
  old.set_protocol_version(static_cast<wire::ProtocolVersion>(2));
  old.mutable_hello()->set_host("old-build");
  ASSERT_TRUE(peer.Send(old.SerializeAsString()));
  std::vector<wire::Envelope> answers;
  for (int i = 0; i < 50 && answers.empty(); ++i) answers = peer.Drain(100);
  ASSERT_EQ(answers.size(), 1u) << "no answer to another protocol version";
  ASSERT_TRUE(answers[0].has_reject());
  EXPECT_EQ(answers[0].reject().peer_protocol_version(), 2u);
  EXPECT_EQ(answers[0].reject().learner_protocol_version(),
            static_cast<uint32_t>(wire::PROTOCOL_VERSION_CURRENT));
  EXPECT_NE(answers[0].reject().reason().find("this peer speaks 2"), std::string::npos);
  const auto s = cluster.Status();
  ASSERT_EQ(s.bad_peers_size(), 1);
  EXPECT_EQ(s.bad_peers(0).count(), 1.0);
  EXPECT_NE(s.bad_peers(0).last_reason().find("protocol version 2"), std::string::npos)
      << s.bad_peers(0).last_reason();
}

}  // namespace
}  // namespace dronerl::testing
