// One learner per run directory: the lock refuses a second holder naming the first's pid and
// takes over a dead holder's file; a fresh run refuses a directory with another run's
// checkpoints, writing nothing; a resumed run prunes only its own series.
#include "learner/run_directory.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "learner/run_directory_lock.h"
#include "learner/serial_trainer.h"

namespace dronerl {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  fs::path dir = fs::path(::testing::TempDir()) / ("dronerl_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kCartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";

TEST(RunDirectoryLock, ASecondHolderIsRefusedNamingTheFirstsPid) {
  const fs::path dir = FreshDir("lock_twice");
  RunDirectoryLock first;
  ASSERT_TRUE(first.Acquire(dir).ok());
  RunDirectoryLock second;  // another open file: flock refuses it even in one process
  const Status s = second.Acquire(dir);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("in use by pid " + std::to_string(getpid())), std::string::npos)
      << s.message();
  EXPECT_EQ(Slurp(dir / "lock"), std::to_string(getpid()) + "\n");
}

TEST(RunDirectoryLock, ADeadHoldersLockIsTakenOver) {
  const fs::path dir = FreshDir("lock_stale");
  std::ofstream(dir / "lock") << "999999\n";  // a pid that holds no flock
  RunDirectoryLock lock;
  ASSERT_TRUE(lock.Acquire(dir).ok());
  EXPECT_EQ(lock.taken_over_from(), 999999);
  EXPECT_EQ(Slurp(dir / "lock"), std::to_string(getpid()) + "\n");
}

TEST(RunDirectoryLock, ASecondRunDirectoryOnTheSamePathIsRefusedBeforeWriting) {
  const fs::path dir = FreshDir("rundir_twice");
  const Config config = LoadConfig(kCartpole);
  RunDirectory first(dir.string(), config, false);
  std::ofstream(dir / "config.yaml") << "the first run's\n";
  try {
    RunDirectory second(dir.string(), config, false);
    FAIL() << "a second RunDirectory on one path was allowed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use by pid"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(dir / "config.yaml"), "the first run's\n");
}

TEST(RunDirectoryLock, AFreshRunBesideAnotherRunsCheckpointsRefusesAndTouchesNothing) {
  const fs::path dir = FreshDir("fresh_beside_old");
  RunSerialTraining(LoadConfig(kCartpole, {"train.total_env_steps=400"}), {dir.string(), false});
  const std::string config_before = Slurp(dir / "config.yaml");
  const std::string metrics_before = Slurp(dir / "metrics.csv");
  try {
    RunSerialTraining(LoadConfig(kCartpole, {"train.total_env_steps=800"}), {dir.string(), false});
    FAIL() << "a fresh run started beside another run's checkpoints";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds another run's checkpoints"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(dir / "config.yaml"), config_before);
  EXPECT_EQ(Slurp(dir / "metrics.csv"), metrics_before);
  // --resume continues it.
  const TrainResult resumed =
      RunSerialTraining(LoadConfig(kCartpole, {"train.total_env_steps=800"}), {dir.string(), true});
  EXPECT_EQ(resumed.env_steps, 800);
}

}  // namespace
}  // namespace dronerl
