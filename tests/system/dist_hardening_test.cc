// "Nothing stalls, nothing is lost", with real processes on loopback: peers written from the
// wire protocol alone (silent, always rejected) leave the barrier and training keeps its
// pace, and a lagging peer re-enters with an accepted rollout; a second learner on a run
// directory in use exits within 5 s naming the holder and touching nothing; a full disk is
// survived and shown in the status; periodic evaluation finishes past silent and refusing
// eval peers and resumes after a failed job; SIGTERM and SIGHUP stop workers and the learner
// with exit code 0; the status reports every process's RSS.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "bench/wire_peers.h"
#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::BinPath;
using testing::ConfigPath;
using testing::EndlessSets;
using testing::LocalCluster;
using testing::ReadFile;
using testing::TempDir;
using testing::WaitFor;

const wire::WorkerStatus* WorkerOnHost(const wire::StatusReport& s, const std::string& host) {
  for (const auto& w : s.workers())
    if (w.host() == host && w.alive()) return &w;
  return nullptr;
}

int LaggingPeers(const wire::StatusReport& s) {
  int n = 0;
  for (const auto& w : s.workers()) n += w.alive() && w.host() == "wire-peer" && w.lagging();
  return n;
}

TEST(DistHardening, PeersThatNeverDeliverAreNeverWaitedForAndOneEntersWithItsFirstRollout) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());  // barrier time-out 1 s
  const size_t real = cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 20; }, 20000));
  const int n_steps = LoadConfig(ConfigPath("smoke.yaml")).a2c.n_steps;
  WirePeer silent(cluster.control(), PeerMode::kSilent, 2, n_steps);
  WirePeer rejected(cluster.control(), PeerMode::kRejected, 2, n_steps);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 3; }, 10000))
      << cluster.LearnerLog();
  const auto before = cluster.Status();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto after = cluster.Status();
  // A peer enters the barrier with its first accepted rollout: these never do, so the barrier
  // never waits for them (waiting would allow one iteration per 1 s time-out).
  EXPECT_GT(after.iteration(), before.iteration() + 40)
      << "training crawls beside peers that never deliver";
  EXPECT_EQ(after.state(), "training");
  EXPECT_EQ(after.workers_alive(), 3u);
  for (const auto& w : after.workers()) {
    if (w.host() != "wire-peer") continue;
    EXPECT_FALSE(w.lagging());
    EXPECT_EQ(w.barriers_missed(), 0u);
  }
  EXPECT_GT(after.bad_messages(), 0u);  // the rejected peer's rollouts, counted and dropped

  // The real worker freezes and is dropped; the silent peer delivers a good rollout for the
  // current version, which is accepted: it is a member from then on and training goes on.
  rejected.Stop();
  cluster.worker(real).Signal(SIGSTOP);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_alive() == 1; }, 5000));
  const uint32_t iteration = cluster.Status().iteration();
  ASSERT_TRUE(WaitFor(
      [&] {
        silent.DeliverRollout();
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const auto s = cluster.Status();
        const auto* peer = WorkerOnHost(s, "wire-peer");
        return peer && peer->env_steps() > 0 && s.iteration() > iteration;
      },
      15000))
      << cluster.LearnerLog();
  cluster.worker(real).Signal(SIGCONT);
}

TEST(DistHardening, ASecondLearnerOnARunDirectoryInUseExitsNamingTheHolder) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());
  const std::string endpoints = ReadFile(dir / "endpoints.json");
  const std::string config = ReadFile(dir / "config.yaml");
  const auto mtime = std::filesystem::last_write_time(dir / "endpoints.json");
  const auto start = std::chrono::steady_clock::now();
  ChildProcess second(
      {BinPath("dronerl-learner"), "--config", ConfigPath("smoke.yaml"), "--run-dir", dir.str()},
      dir / "second.out");
  const auto code = second.Wait(5000);
  ASSERT_TRUE(code.has_value()) << "the second learner still runs after 5 s";
  EXPECT_NE(*code, 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  const std::string out = ReadFile(dir / "second.out");
  EXPECT_NE(out.find("in use by pid " + std::to_string(cluster.learner().pid())), std::string::npos)
      << out;
  EXPECT_EQ(ReadFile(dir / "endpoints.json"), endpoints);
  EXPECT_EQ(ReadFile(dir / "config.yaml"), config);
  EXPECT_EQ(std::filesystem::last_write_time(dir / "endpoints.json"), mtime);
  EXPECT_EQ(cluster.Status().state(), "waiting_for_workers");  // the first is unharmed

  // The holder dies without a word: its lock file is stale and the next learner takes it.
  const int dead = cluster.learner().pid();
  cluster.learner().Signal(SIGKILL);
  ASSERT_TRUE(cluster.learner().Wait(5000).has_value());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());
  EXPECT_NE(cluster.LearnerLog().find("took over the lock of pid " + std::to_string(dead)),
            std::string::npos)
      << cluster.LearnerLog();
}

// A tmpfs of a few MiB mounted on a directory for the test's life (root only).
class SmallTmpfs {
 public:
  explicit SmallTmpfs(const std::string& path) : path_(path) {
    std::filesystem::create_directories(path);
    mounted_ = ::mount("tmpfs", path.c_str(), "tmpfs", 0, "size=8m") == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string path_;
  bool mounted_ = false;
  std::string error_;
};

// Fills the file system of `path` until it refuses: returns the bytes written.
int64_t FillDisk(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  const std::string block(64 << 10, 'x');
  int64_t written = 0;
  while (out.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    out.flush();
    if (!out) break;
    written += static_cast<int64_t>(block.size());
  }
  return written;
}

TEST(DistHardening, AFullDiskIsShownInTheStatusAndTrainingGoesOn) {
  TempDir dir;
  const std::string run = dir / "run";
  SmallTmpfs disk(run);  // destroyed after the cluster: the processes go first
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.error();
  LocalCluster cluster(run);
  auto sets = EndlessSets();
  // Rows every 0.1 s: a full disk still takes a row into the file's last page, so a refusal
  // comes once that page is full (about 40 rows).
  sets.insert(sets.end(), {"train.checkpoint_every_iters=20", "train.keep_checkpoints=1",
                           "train.log_every_s=0.1"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor([&] { return !cluster.Status().last_checkpoint().empty(); }, 20000));
  FillDisk(run + "/filler");
  wire::StatusReport s;
  ASSERT_TRUE(WaitFor(
      [&] {
        s = cluster.Status();
        return !s.last_checkpoint_error().empty();
      },
      10000))
      << cluster.LearnerLog();
  EXPECT_NE(s.last_checkpoint_error().find("No space left"), std::string::npos)
      << s.last_checkpoint_error();
  const uint32_t iteration = s.iteration();
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > iteration + 60; }, 10000))
      << "training stopped on a full disk";
  EXPECT_TRUE(cluster.learner().running());
  // Each refused checkpoint frees its temporary file's blocks, so keep the disk full until a
  // metrics row is refused too.
  int fillers = 0;
  ASSERT_TRUE(WaitFor(
      [&] {
        FillDisk(run + "/filler-" + std::to_string(++fillers));
        return !cluster.Status().last_metrics_error().empty();
      },
      20000));
  // Space again: the next checkpoint and metrics row succeed and clear the errors.
  std::filesystem::remove(run + "/filler");
  for (int i = 1; i <= fillers; ++i) std::filesystem::remove(run + "/filler-" + std::to_string(i));
  ASSERT_TRUE(WaitFor(
      [&] {
        s = cluster.Status();
        return s.last_checkpoint_error().empty() && s.last_metrics_error().empty();
      },
      10000))
      << s.last_checkpoint_error() << " / " << s.last_metrics_error();
  // The newest checkpoint loads (the one the status named may be pruned by now: keep 1).
  proto::Checkpoint checkpoint;
  EXPECT_TRUE(CheckpointStore(run + "/checkpoints", 1).LoadNewest(nullptr, &checkpoint));
  // metrics.csv holds only whole rows (a refused row is cut back off).
  std::ifstream metrics(run + "/metrics.csv");
  std::string line;
  std::getline(metrics, line);
  const auto columns = std::count(line.begin(), line.end(), ',');
  while (std::getline(metrics, line))
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
}

TEST(DistHardening, PeriodicEvaluationFinishesPastBadEvalPeersAndResumesAfterAFailure) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  auto sets = EndlessSets();
  sets.insert(sets.end(), {"eval.every_iters=30", "eval.routes_during_training=20",
                           "eval.task_timeout_s=1", "eval.max_task_attempts=3"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  WirePeer refusing(cluster.control(), PeerMode::kEvalRefusing);
  ASSERT_TRUE(WaitFor([&] { return refusing.welcomed(); }, 5000));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // ready before training
  cluster.StartWorker(2, "train");
  // The refusing peer is the only eval worker: each job fails, naming its routes, and the
  // next periodic evaluation starts anyway.
  ASSERT_TRUE(WaitFor(
      [&] {
        const std::string log = cluster.LearnerLog();
        return log.find("periodic evaluation (pool job 2)") != std::string::npos;
      },
      30000))
      << cluster.LearnerLog();
  std::string log = cluster.LearnerLog();
  EXPECT_NE(log.find("failed: task 0 of job 1 (train routes 0-9) failed 3 times"),
            std::string::npos)
      << log;
  // A silent eval peer and a real eval worker join: every later job completes on the real
  // one, past the refusals and the silent peer's deadlines (3 tries: the silent peer, the
  // refusing one, the real worker).
  WirePeer silent(cluster.control(), PeerMode::kEvalSilent);
  cluster.StartWorker(2, "eval");
  ASSERT_TRUE(WaitFor(
      [&] {
        return cluster.LearnerLog().find("20 routes in") != std::string::npos &&
               silent.tasks_seen() > 0;
      },
      60000))
      << cluster.LearnerLog();
  EXPECT_TRUE(cluster.learner().running());
  EXPECT_GT(refusing.tasks_seen(), 0);
}

TEST(DistHardening, SigtermAndSighupStopWorkersAndTheLearnerWithExitCodeZero) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), EndlessSets());
  const size_t a = cluster.StartWorker(2, "train");
  const size_t b = cluster.StartWorker(2, "eval");
  wire::StatusReport s;
  ASSERT_TRUE(WaitFor(
      [&] {
        s = cluster.Status();
        if (s.iteration() < 10 || s.workers_size() < 2) return false;
        for (const auto& w : s.workers())
          if (w.rss_mib() <= 0) return false;  // each reports its RSS with its heartbeats
        return true;
      },
      20000))
      << cluster.LearnerLog();
  EXPECT_GT(s.rss_mib(), 1.0);
  for (const auto& w : s.workers()) EXPECT_GT(w.rss_mib(), 1.0);
  cluster.worker(a).Signal(SIGTERM);
  cluster.worker(b).Signal(SIGHUP);
  EXPECT_EQ(cluster.worker(a).Wait(5000), 0);
  EXPECT_EQ(cluster.worker(b).Wait(5000), 0);
  cluster.learner().Signal(SIGHUP);
  EXPECT_EQ(cluster.learner().Wait(10000), 0) << cluster.LearnerLog();
  EXPECT_NE(cluster.LearnerLog().find("learner stopped (signal)"), std::string::npos);
}

}  // namespace
}  // namespace dronerl
