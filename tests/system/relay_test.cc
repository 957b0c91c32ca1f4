// dronerl-relay in a real run: a learner, one relay and two workers on loopback train the
// smoke config to completion with both workers' weights coming through the relay, and the
// learner's weights socket has exactly one subscriber the whole time (its TCP connections, read
// from /proc/net/tcp), where without the relay it would have one per worker; and `dronerl train
// --workers 2 --relay`, which wires the same.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <sstream>

#include "common/net/curve_keys.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::BinPath;
using testing::ConfigPath;
using testing::LocalCluster;
using testing::ReadFile;
using testing::TempDir;
using testing::WaitFor;

int PortOf(const std::string& endpoint) {
  return std::stoi(endpoint.substr(endpoint.rfind(':') + 1));
}

// Established TCP connections whose local end is `port` (IPv4 and IPv6): the peers a socket
// bound there has now.
int EstablishedOnPort(int port) {
  int count = 0;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state;
      fields >> slot >> local >> remote >> state;
      const int local_port = std::stoi(local.substr(local.rfind(':') + 1), nullptr, 16);
      if (local_port == port && state == "01") ++count;
    }
  }
  return count;
}

// A dronerl-relay with `args` after --endpoint-file DIR/relay.endpoint, output in
// DIR/relay.out; `endpoint` gets where its workers connect ("" when it never listened).
ChildProcess StartRelay(const TempDir& dir, const std::vector<std::string>& args,
                        std::string* endpoint) {
  const std::string endpoint_file = dir / "relay.endpoint";
  std::vector<std::string> argv = {BinPath("dronerl-relay"), "--endpoint-file", endpoint_file};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess relay(argv, dir / "relay.out");
  (void)WaitFor(
      [&] {
        std::istringstream(ReadFile(endpoint_file)) >> *endpoint;
        return !endpoint->empty() || !relay.running();
      },
      10000);
  return relay;
}

TEST(Relay, TwoWorkersTrainTheSmokeRunThroughOneRelay) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  auto sets = testing::FastClusterSets();
  sets.push_back("train.total_env_steps=12000");  // long enough to look at the sockets mid-run
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  std::string error;
  const std::string learner_weights = EndpointFromRunDir(cluster.run_dir(), "weights", &error);
  ASSERT_FALSE(learner_weights.empty()) << error;

  std::string relay_endpoint;
  ChildProcess relay = StartRelay(
      dir, {"--learner-weights", learner_weights, "--bind-host", "127.0.0.1"}, &relay_endpoint);
  ASSERT_FALSE(relay_endpoint.empty()) << ReadFile(dir / "relay.out");
  cluster.StartWorker(2, "train", {"--weights-endpoint", relay_endpoint});
  cluster.StartWorker(2, "train", {"--weights-endpoint", relay_endpoint});

  // Mid-run, once both workers have joined (the first starts the run alone): the relay
  // serves both, and the learner's weights socket serves the relay alone.
  ASSERT_TRUE(WaitFor(
      [&] {
        return cluster.Status().iteration() >= 20 && EstablishedOnPort(PortOf(relay_endpoint)) == 2;
      },
      60000))
      << cluster.LearnerLog();
  EXPECT_EQ(EstablishedOnPort(PortOf(learner_weights)), 1);

  const auto learner_exit = cluster.learner().Wait(180000);
  ASSERT_TRUE(learner_exit.has_value()) << "the run did not finish: " << cluster.LearnerLog();
  EXPECT_EQ(*learner_exit, 0) << cluster.LearnerLog();
  EXPECT_NE(cluster.LearnerLog().find("learner stopped (total_env_steps)"), std::string::npos)
      << cluster.LearnerLog();

  kill(relay.pid(), SIGTERM);
  const auto relay_exit = relay.Wait(10000);
  ASSERT_TRUE(relay_exit.has_value()) << "SIGTERM did not stop the relay";
  EXPECT_EQ(*relay_exit, 0);
  const std::string log = ReadFile(dir / "relay.out");
  EXPECT_NE(log.find("relay: 2 subscribers"), std::string::npos) << log;
  // Every iteration's broadcast passed through (the workers rarely need to ask the learner).
  const auto at = log.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << log;
  EXPECT_GE(std::stoll(log.substr(at + 14)), 100) << log;
}

// `dronerl train --workers 2 --relay`: the launcher starts one relay and points its workers at it.
TEST(Relay, TrainWorkersWithRelayFinishesThroughTheRelay) {
  TempDir dir;
  std::vector<std::string> args = {
      BinPath("dronerl"),       "train",     "--workers", "2", "--relay", "--config",
      ConfigPath("smoke.yaml"), "--run-dir", dir / "run"};
  for (const std::string& set : testing::FastClusterSets()) args.insert(args.end(), {"--set", set});
  ChildProcess train(args, dir / "train.out");
  const auto code = train.Wait(180000);
  ASSERT_TRUE(code.has_value()) << "the run did not finish: " << ReadFile(dir / "train.out");
  EXPECT_EQ(*code, 0) << ReadFile(dir / "train.out");
  const std::string log = ReadFile(dir / "run/relay.log");
  EXPECT_NE(log.find("relay: 2 subscribers"), std::string::npos) << log;
  EXPECT_NE(log.find("stopped after "), std::string::npos) << "no clean stop on SIGTERM: " << log;
}

// With CURVE on both sides: the relay is the learner's client with its own key (on the learner's
// allow-list) and its workers' server with another; the workers train through it, and a
// subscriber whose key is not on the relay's list gets no broadcast.
TEST(Relay, CurveOnBothSidesKeepsOutAnUnknownSubscriber) {
  ASSERT_TRUE(CurveAvailable());
  TempDir dir;
  const std::string keys = dir / "keys";
  std::filesystem::create_directories(keys);
  for (const char* name : {"learner", "relay_client", "relay_server", "worker"})
    WriteCurveKeyPair(keys, name);
  const std::string k = keys + "/";
  std::ofstream(k + "learner_allowed") << ReadCurveKeyFile(k + "worker.public") << "\n"
                                       << ReadCurveKeyFile(k + "relay_client.public") << "\n";
  std::ofstream(k + "relay_allowed") << ReadCurveKeyFile(k + "worker.public") << "\n";

  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  auto sets = testing::FastClusterSets();
  sets.insert(sets.end(), {"train.total_env_steps=12000", "security.enabled=true",
                           "security.server_secret_key_file=" + k + "learner.secret",
                           "security.server_public_key_file=" + k + "learner.public",
                           "security.allowed_keys_file=" + k + "learner_allowed"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  std::string error;
  const std::string learner_weights = EndpointFromRunDir(cluster.run_dir(), "weights", &error);
  ASSERT_FALSE(learner_weights.empty()) << error;
  std::string relay_endpoint;
  ChildProcess relay = StartRelay(
      dir,
      {"--learner-weights", learner_weights, "--bind-host", "127.0.0.1", "--server-public-key",
       k + "learner.public", "--secret-key", k + "relay_client.secret", "--relay-secret-key",
       k + "relay_server.secret", "--relay-public-key", k + "relay_server.public", "--allowed-keys",
       k + "relay_allowed"},
      &relay_endpoint);
  ASSERT_FALSE(relay_endpoint.empty()) << ReadFile(dir / "relay.out");

  // An intruder: a CURVE client of the relay with a key on no list.
  zmq::context_t context(1);
  zmq::socket_t intruder(context, zmq::socket_type::sub);
  const CurveKeyPair stranger = GenerateCurveKeyPair();
  intruder.set(zmq::sockopt::linger, 0);
  intruder.set(zmq::sockopt::curve_serverkey, ReadCurveKeyFile(k + "relay_server.public"));
  intruder.set(zmq::sockopt::curve_publickey, stranger.public_key);
  intruder.set(zmq::sockopt::curve_secretkey, stranger.secret_key);
  intruder.set(zmq::sockopt::subscribe, "");
  intruder.connect(relay_endpoint);

  const std::vector<std::string> worker_keys = {
      "--server-public-key",         k + "learner.public",     "--secret-key",
      k + "worker.secret",           "--weights-endpoint",     relay_endpoint,
      "--weights-server-public-key", k + "relay_server.public"};
  cluster.StartWorker(2, "train", worker_keys);
  cluster.StartWorker(2, "train", worker_keys);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() >= 20; }, 60000))
      << cluster.LearnerLog() << ReadFile(dir / "relay.out");
  EXPECT_EQ(EstablishedOnPort(PortOf(learner_weights)), 1);
  const auto learner_exit = cluster.learner().Wait(180000);
  ASSERT_TRUE(learner_exit.has_value()) << "the run did not finish: " << cluster.LearnerLog();
  EXPECT_EQ(*learner_exit, 0) << cluster.LearnerLog();

  zmq::message_t leaked;
  EXPECT_FALSE(intruder.recv(leaked, zmq::recv_flags::dontwait).has_value())
      << "a key on no allow-list received a broadcast";
  kill(relay.pid(), SIGTERM);
  ASSERT_TRUE(relay.Wait(10000).has_value());
  const std::string log = ReadFile(dir / "relay.out");
  EXPECT_NE(log.find("relay: 2 subscribers"), std::string::npos) << log;
  EXPECT_EQ(log.find("relay: 3 subscribers"), std::string::npos) << log;
  const auto at = log.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << log;
  EXPECT_GE(std::stoll(log.substr(at + 14)), 100) << log;
}

// What the relay holds is bounded: a broadcast over --max-message-mb never reaches a worker
// (up to twice the limit the relay reads and drops it; beyond, libzmq drops the publisher's
// connection as it reads the size), and the relay reconnects and forwards the next one. The
// publisher here is a plain PUB of the test's own.
TEST(Relay, ABroadcastOverTheSizeLimitIsNotPassedOn) {
  TempDir dir;
  zmq::context_t context(1);
  zmq::socket_t publisher(context, zmq::socket_type::pub);
  publisher.set(zmq::sockopt::linger, 0);
  publisher.bind("tcp://127.0.0.1:*");
  const std::string upstream = publisher.get(zmq::sockopt::last_endpoint);
  std::string relay_endpoint;
  ChildProcess relay =
      StartRelay(dir, {"--learner-weights", upstream, "--max-message-mb", "1"}, &relay_endpoint);
  ASSERT_FALSE(relay_endpoint.empty()) << ReadFile(dir / "relay.out");
  zmq::socket_t worker(context, zmq::socket_type::sub);
  worker.set(zmq::sockopt::linger, 0);
  worker.set(zmq::sockopt::subscribe, "");
  worker.connect(relay_endpoint);
  const std::string small(1000, 's');
  const std::string large(3 << 19, 'l');  // 1.5 MB: over the 1 MB limit, read and dropped
  const std::string huge(3 << 20, 'h');   // 3 MB: over twice it, the connection is dropped
  // Both ends joined: small messages come through.
  zmq::message_t received;
  ASSERT_TRUE(WaitFor(
      [&] {
        publisher.send(zmq::buffer(small), zmq::send_flags::dontwait);
        return worker.recv(received, zmq::recv_flags::dontwait).has_value();
      },
      10000));
  publisher.send(zmq::buffer(large), zmq::send_flags::none);
  publisher.send(zmq::buffer(huge), zmq::send_flags::none);
  // The relay survives, connects afresh after its silence and forwards again; nothing of
  // the two large messages ever arrives.
  int small_after = 0;
  ASSERT_TRUE(WaitFor(
      [&] {
        publisher.send(zmq::buffer(small), zmq::send_flags::dontwait);
        while (worker.recv(received, zmq::recv_flags::dontwait)) {
          EXPECT_EQ(received.size(), small.size()) << "the relay passed on an oversized message";
          ++small_after;
        }
        return small_after >= 3;
      },
      20000));
  EXPECT_TRUE(relay.running());
  kill(relay.pid(), SIGTERM);
  const auto code = relay.Wait(10000);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  const std::string log = ReadFile(dir / "relay.out");
  EXPECT_NE(log.find("(1 dropped, "), std::string::npos) << log;  // the 1.5 MB one
  EXPECT_EQ(log.find(", 0 upstream reconnects"), std::string::npos) << log;
}

}  // namespace
}  // namespace dronerl
