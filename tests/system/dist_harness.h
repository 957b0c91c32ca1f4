// What the distributed-system tests share: paths of the built programs, a temporary run
// directory, and a LocalCluster that owns a learner and workers as real child processes on
// loopback (ports always picked by the system) and kills them all when the test ends, even
// when it fails.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "common/app/status_client.h"
#include "common/base/child_process.h"
#include "common/rl/rollout.h"
#include "common/wire/wire.h"
#include "wire.pb.h"

namespace dronerl::testing {

inline std::string BinPath(const std::string& program) {
  return std::string(DRONERL_BIN_DIR) + "/" + program;
}
inline std::string ConfigPath(const std::string& name) {
  return std::string(DRONERL_SOURCE_DIR) + "/configs/" + name;
}

// A fresh directory under /tmp, removed with everything in it at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "dronerl-dist-XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Polls `done` every 20 ms for up to `timeout_ms`; true when it held.
// The whole content of a file ("" when it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline bool WaitFor(const std::function<bool()>& done, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

// Fast failure detection for tests: heartbeats every 100 ms, dropped after 0.5 s of silence.
inline std::vector<std::string> FastClusterSets() {
  return {"cluster.heartbeat_interval_ms=100", "cluster.heartbeat_liveness=5",
          "cluster.barrier_timeout_ms=1000"};
}

// A config that trains until the test ends it.
inline std::vector<std::string> EndlessSets() {
  auto sets = FastClusterSets();
  sets.insert(sets.end(), {"train.total_env_steps=1000000000", "train.max_wall_s=120",
                           "train.num_envs=2", "train.log_every_s=0.5"});
  return sets;
}

// A well-formed rollout of 2 envs x 5 steps of the drone's 12-float observation, every
// observation float 0.5 but the first step's eighth, `eighth` (a test's odd value).
inline wire::Envelope SmallRollout(float eighth = 0.5f) {
  Rollout r;
  r.num_envs = 2;
  r.n_steps = 5;
  r.obs_size = 12;
  r.obs.assign(2 * 5 * 12, 0.5f);
  r.obs[7] = eighth;
  r.actions.assign(10, 1);
  r.rewards.assign(10, 0.1f);
  r.terminated.assign(10, 0);
  r.truncated.assign(10, 0);
  r.last_obs.assign(2 * 12, 0.5f);
  wire::Envelope envelope;
  RolloutToWire(r, envelope.mutable_rollout());
  return envelope;
}

// A peer on the learner's control socket written from the wire alone: it sends whatever bytes
// a test wants, and can say hello as a worker would.
class RawPeer {
 public:
  explicit RawPeer(const std::string& endpoint) : socket_(context_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.set(zmq::sockopt::sndtimeo, 2000);
    socket_.connect(endpoint);
  }
  bool Send(const std::string& bytes) {
    return socket_.send(zmq::buffer(bytes), zmq::send_flags::none).has_value();
  }
  bool Send(wire::Envelope envelope) { return Send(EncodeEnvelope(envelope)); }
  // Hello as a worker of `envs` envs in `role`; true when a welcome came back within 5 s.
  bool Hello(int envs, wire::Role role, const std::string& host = "raw-peer") {
    wire::Envelope hello;
    hello.mutable_hello()->set_host(host);
    hello.mutable_hello()->set_envs(envs);
    hello.mutable_hello()->set_role(role);
    if (!Send(hello)) return false;
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    zmq::message_t welcome;
    return zmq::poll(&item, 1, std::chrono::milliseconds(5000)) > 0 &&
           socket_.recv(welcome).has_value();
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

class LocalCluster {
 public:
  explicit LocalCluster(std::string run_dir) : run_dir_(std::move(run_dir)) {}

  // Starts dronerl-learner with `config` and `sets`; waits until it listens.
  void StartLearner(const std::string& config, const std::vector<std::string>& sets,
                    bool resume = false) {
    std::filesystem::remove(run_dir_ + "/endpoints.json");
    std::vector<std::string> args = {BinPath("dronerl-learner"), "--config", config, "--run-dir",
                                     run_dir_};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    if (resume) args.push_back("--resume");
    learner_ = std::make_unique<ChildProcess>(args, run_dir_ + "/learner.out");
    std::string error;
    ASSERT_TRUE(WaitFor(
        [&] {
          control_ = EndpointFromRunDir(run_dir_, "control", &error);
          status_ = EndpointFromRunDir(run_dir_, "status", &error);
          return !control_.empty() || !learner_->running();
        },
        15000));
    ASSERT_FALSE(control_.empty()) << "the learner did not start: " << LearnerLog();
  }

  // Starts one dronerl-worker (with `extra` flags after its own); returns its index.
  size_t StartWorker(int envs, const std::string& role = "train",
                     const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {BinPath("dronerl-worker"), "--learner", control_, "--envs",
                                     std::to_string(envs),      "--role",    role};
    args.insert(args.end(), extra.begin(), extra.end());
    workers_.emplace_back(args,
                          run_dir_ + "/worker-" + std::to_string(workers_.size() + 1) + ".out");
    return workers_.size() - 1;
  }

  // The learner's status, or a report with state "unreachable".
  wire::StatusReport Status(int timeout_ms = 1000) const {
    wire::StatusReport report;
    const StatusAnswer answer = QueryStatus(status_, timeout_ms, 2);
    std::string error;
    if (!answer.ok || !ParseStatusJson(answer.json, &report, &error))
      report.set_state("unreachable");
    return report;
  }

  std::string LearnerLog() const {
    std::ifstream in(run_dir_ + "/learner.out");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  ChildProcess& learner() { return *learner_; }
  ChildProcess& worker(size_t i) { return workers_[i]; }
  const std::string& control() const { return control_; }
  const std::string& status_endpoint() const { return status_; }
  const std::string& run_dir() const { return run_dir_; }

 private:
  std::string run_dir_;
  std::unique_ptr<ChildProcess> learner_;
  std::vector<ChildProcess> workers_;  // destroyed (killed) before the learner
  std::string control_;
  std::string status_;
};

}  // namespace dronerl::testing
