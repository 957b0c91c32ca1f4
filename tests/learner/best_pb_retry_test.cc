// A best.pb that could not be written (a directory planted where it goes: root ignores file
// modes) is retried at each later checkpoint, its error kept in last_checkpoint_error across a
// checkpoint that succeeds, until the obstacle goes and best.pb is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "learner/training_session.h"

namespace dronerl {
namespace {
namespace fs = std::filesystem;

const std::string kCartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";

TEST(BestPbRetry, AFailedBestPbIsRetriedAtEachCheckpointUntilItIsWritten) {
  const fs::path run = fs::path(::testing::TempDir()) / "dronerl_best_retry";
  fs::remove_all(run);
  TrainingSession session(LoadConfig(kCartpole), run.string(), false, 1);
  // A directory where best.pb goes: the rename onto it fails.
  const fs::path best = run / "checkpoints" / "best.pb";
  fs::create_directories(best / "obstacle");
  session.HoldBestCandidate();
  session.NoteEvalSuccess(0.5);
  EXPECT_NE(session.last_checkpoint_error().find("best.pb"), std::string::npos);

  // A normal checkpoint succeeds, and best.pb is tried again and fails again: the error stays.
  EXPECT_FALSE(session.SaveCheckpoint().ok());
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "checkpoint-000000000000.pb"));
  EXPECT_NE(session.last_checkpoint_error().find("best.pb"), std::string::npos)
      << session.last_checkpoint_error();
  EXPECT_TRUE(session.best_checkpoint().empty());

  // The obstacle goes: the next checkpoint writes best.pb, the held one, and clears the error.
  fs::remove_all(best);
  EXPECT_TRUE(session.SaveCheckpoint().ok());
  EXPECT_EQ(session.last_checkpoint_error(), "");
  EXPECT_EQ(session.best_checkpoint(), best.string());
  proto::Checkpoint written;
  ASSERT_TRUE(ReadCheckpointFile(best, &written).ok());
  EXPECT_DOUBLE_EQ(written.counters().best_eval_rate(), 0.5);
}

}  // namespace
}  // namespace dronerl
