// The distributed system's commands as a user runs them: `dronerl status` against a live
// learner and against none (a clear message, no hang), and `dronerl train --workers N`
// finishing, failing and being interrupted.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <sstream>

#include "common/app/config.h"
#include "common/base/build_info.h"
#include "common/rl/checkpoint.h"
#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::BinPath;
using testing::ConfigPath;
using testing::LocalCluster;
using testing::ReadFile;
using testing::TempDir;
using testing::WaitFor;

// Runs `dronerl args...` to completion; returns the exit code, output in *out.
int RunDronerl(const std::vector<std::string>& args, const TempDir& dir, std::string* out,
               int timeout_ms = 60000) {
  std::vector<std::string> argv = {BinPath("dronerl")};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string log = dir / "dronerl.out";
  std::filesystem::remove(log);
  ChildProcess process(argv, log);
  const auto code = process.Wait(timeout_ms);
  *out = ReadFile(log);
  return code.value_or(-1);
}

TEST(DistStatus, NoLearnerGivesAClearMessageWithinTheTimeOut) {
  TempDir dir;
  std::string out;
  const auto start = std::chrono::steady_clock::now();
  const int code = RunDronerl({"status", "--learner", "tcp://127.0.0.1:9", "--timeout-ms", "200"},
                              dir, &out, 10000);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("no learner answered at tcp://127.0.0.1:9"), std::string::npos) << out;
  EXPECT_LT(seconds, 5.0);
  EXPECT_EQ(RunDronerl({"status", "--run-dir", dir / "nothing-here"}, dir, &out), 1);
  EXPECT_NE(out.find("endpoints.json"), std::string::npos) << out;
}

TEST(DistStatus, ShowsTheWorkersTableAndTheRawJson) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  auto sets = testing::FastClusterSets();
  sets.insert(sets.end(), {"train.total_env_steps=1000000000", "train.max_wall_s=60"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2);
  cluster.StartWorker(1);
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration() > 3; }, 20000));
  // The iteration time split fills after the first rate window (about a second).
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().iteration_us().update() > 0; }, 20000));
  const wire::IterationTimes split = cluster.Status().iteration_us();
  EXPECT_GT(split.waiting(), 0.0);
  EXPECT_GT(split.collect(), 0.0);
  EXPECT_GT(split.publish(), 0.0);
  std::string out;
  // By the control endpoint (what workers use) and by the run directory.
  ASSERT_EQ(RunDronerl({"status", "--learner", cluster.control()}, dir, &out), 0) << out;
  EXPECT_NE(out.find("state training"), std::string::npos) << out;
  EXPECT_NE(out.find("workers alive 2 of 2"), std::string::npos) << out;
  EXPECT_NE(out.find("heard_ms"), std::string::npos) << out;  // the workers table
  EXPECT_NE(out.find("per iteration: waiting"), std::string::npos) << out;
  ASSERT_EQ(RunDronerl({"status", "--run-dir", dir / "run", "--json"}, dir, &out), 0) << out;
  wire::StatusReport report;
  std::string error;
  ASSERT_TRUE(ParseStatusJson(out, &report, &error)) << error << "\n" << out;
  EXPECT_EQ(report.workers_size(), 2);
  EXPECT_GT(report.env_steps(), 0);
  for (const char* key :
       {"\"state\"", "\"iteration\"", "\"policy_version\"", "\"env_steps\"", "\"steps_per_sec\"",
        "\"episodes\"", "\"success_rate\"", "\"mean_return\"", "\"workers_alive\"",
        "\"last_heartbeat_ms\"", "\"rollouts_dropped\"", "\"last_checkpoint\"", "\"bad_messages\"",
        "\"build\""})
    EXPECT_NE(out.find(key), std::string::npos) << key;
  EXPECT_EQ(report.build(), BuildLine());
}

// Each program's --version prints the build line (commit, build type, CPU target, compiler)
// and exits 0, before any required flag is asked for.
TEST(DistLaunch, EveryProgramPrintsTheBuildLine) {
  TempDir dir;
  for (const char* program : {"dronerl", "dronerl-learner", "dronerl-worker"}) {
    const std::string log = dir / (std::string(program) + ".out");
    ChildProcess process({BinPath(program), "--version"}, log);
    EXPECT_EQ(process.Wait(10000).value_or(-1), 0) << program;
    EXPECT_EQ(ReadFile(log), std::string(BuildLine()) + "\n") << program;
  }
  EXPECT_NE(BuildLine().find(" commit "), std::string_view::npos) << BuildLine();
}

TEST(DistLaunch, TrainWithWorkersFinishesAndWritesTheRun) {
  TempDir dir;
  std::string out;
  ASSERT_EQ(
      RunDronerl({"train", "--workers", "2", "--config", ConfigPath("smoke.yaml"), "--run-dir",
                  dir / "run", "--set", "train.num_envs=2", "--set", "train.total_env_steps=1000"},
                 dir, &out),
      0)
      << out;
  EXPECT_NE(out.find("learner stopped (total_env_steps)"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "run/metrics.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "run/worker-2.log"));
  EXPECT_FALSE(std::filesystem::is_empty(dir / "run/checkpoints"));
  // The run records the build that ran it: config.yaml's first line (a YAML comment) and
  // every checkpoint.
  const std::string config = ReadFile(dir / "run/config.yaml");
  EXPECT_EQ(config.substr(0, config.find('\n')), "# " + std::string(BuildLine()));
  EXPECT_NO_THROW(ParseConfig(config, "config.yaml"));
  for (const auto& file : std::filesystem::directory_iterator(dir / "run/checkpoints")) {
    if (file.path().extension() != ".pb") continue;
    proto::Checkpoint checkpoint;
    ASSERT_TRUE(ReadCheckpointFile(file.path(), &checkpoint).ok()) << file.path();
    EXPECT_EQ(checkpoint.build(), BuildLine()) << file.path();
  }
}

TEST(DistLaunch, AFailingLearnerMakesTheLaunchFail) {
  TempDir dir;
  std::string out;
  // --resume in an empty run directory: the learner cannot start.
  const int code = RunDronerl({"train", "--workers", "2", "--config", ConfigPath("smoke.yaml"),
                               "--run-dir", dir / "run", "--resume"},
                              dir, &out);
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("no loadable checkpoint"), std::string::npos) << out;
}

TEST(DistLaunch, InterruptStopsEverythingCleanly) {
  TempDir dir;
  ChildProcess launch({BinPath("dronerl"), "train", "--workers", "2", "--config",
                       ConfigPath("smoke.yaml"), "--run-dir", dir / "run", "--set",
                       "train.total_env_steps=1000000000", "--set", "train.max_wall_s=60"},
                      dir / "launch.out");
  ASSERT_TRUE(WaitFor(
      [&] {
        std::string error;
        const std::string status = EndpointFromRunDir(dir / "run", "status", &error);
        if (status.empty()) return false;
        const StatusAnswer answer = QueryStatus(status, 500, 1);
        wire::StatusReport report;
        return answer.ok && ParseStatusJson(answer.json, &report, &error) && report.iteration() > 3;
      },
      30000))
      << ReadFile(dir / "launch.out");
  launch.Signal(SIGINT);
  const auto code = launch.Wait(15000);
  ASSERT_TRUE(code.has_value()) << "the launcher did not stop";
  EXPECT_EQ(*code, 0) << ReadFile(dir / "launch.out");
  EXPECT_NE(ReadFile(dir / "launch.out").find("learner stopped (signal)"), std::string::npos);
  EXPECT_FALSE(std::filesystem::is_empty(dir / "run/checkpoints"));  // the final checkpoint
}

}  // namespace
}  // namespace dronerl
