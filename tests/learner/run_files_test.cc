// The files a run writes in its directory against a hostile file system: a symbolic link
// planted in place of metrics.csv, config.yaml, train.log, the lock, greedy_eval.csv, a
// checkpoint or best.pb
// is refused with an error naming it and never followed (the file it points to stays as it
// was), and a refused write leaves no temporary behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "learner/greedy_validation.h"
#include "learner/training_session.h"

namespace dronerl {
namespace {
namespace fs = std::filesystem;

const std::string kCartpole = std::string(DRONERL_SOURCE_DIR) + "/configs/cartpole.yaml";

fs::path FreshDir(const std::string& name) {
  fs::path dir = fs::path(::testing::TempDir()) / ("dronerl_files_" + name);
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

// A file outside the run directory, and a link to it planted at `link`.
fs::path PlantLink(const fs::path& link, const std::string& name) {
  fs::path outside = FreshDir("outside_" + name) / "precious.txt";
  std::ofstream(outside) << "precious\n";
  fs::create_directories(link.parent_path());
  fs::create_symlink(outside, link);
  return outside;
}

TEST(RunFiles, ALinkInPlaceOfAStartUpFileIsRefusedNotFollowed) {
  for (const std::string name : {"metrics.csv", "config.yaml", "train.log", "lock"}) {
    const fs::path run = FreshDir("startup_" + name);
    const fs::path outside = PlantLink(run / name, name);
    try {
      TrainingSession session(LoadConfig(kCartpole), run.string(), false, 1);
      ADD_FAILURE() << "a link at " << name << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
    }
    EXPECT_EQ(Slurp(outside), "precious\n") << name;
    EXPECT_TRUE(fs::is_symlink(run / name)) << name;
  }
}

TEST(RunFiles, ALinkInPlaceOfGreedyEvalCsvIsRefusedNotFollowed) {
  const fs::path run = FreshDir("greedy_eval");
  const fs::path outside = PlantLink(run / "greedy_eval.csv", "greedy_eval");
  const Config config =
      LoadConfig(std::string(DRONERL_SOURCE_DIR) + "/configs/smoke.yaml", {"eval.every_iters=5"});
  try {
    GreedyValidation validation(config, run / "greedy_eval.csv");
    ADD_FAILURE() << "a link at greedy_eval.csv was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(outside), "precious\n");
}

TEST(RunFiles, ALinkInPlaceOfACheckpointOrBestPbIsRefusedNotFollowed) {
  const fs::path run = FreshDir("checkpoint_link");
  TrainingSession session(LoadConfig(kCartpole), run.string(), false, 1);
  // The next checkpoint's name (iteration 0) and best.pb, planted while the run goes on.
  const fs::path checkpoint = run / "checkpoints" / "checkpoint-000000000000.pb";
  const fs::path outside = PlantLink(checkpoint, "checkpoint");
  const Status s = session.SaveCheckpoint();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(session.last_checkpoint_error().find("symbolic link"), std::string::npos)
      << session.last_checkpoint_error();
  EXPECT_NE(session.last_checkpoint_error().find(checkpoint.string()), std::string::npos)
      << session.last_checkpoint_error();
  EXPECT_EQ(Slurp(outside), "precious\n");
  EXPECT_TRUE(fs::is_symlink(checkpoint));

  const fs::path best = run / "checkpoints" / "best.pb";
  const fs::path best_outside = PlantLink(best, "best");
  session.HoldBestCandidate();
  session.NoteEvalSuccess(0.5);
  EXPECT_NE(session.last_checkpoint_error().find("best.pb"), std::string::npos)
      << session.last_checkpoint_error();
  EXPECT_NE(session.last_checkpoint_error().find("symbolic link"), std::string::npos)
      << session.last_checkpoint_error();
  EXPECT_EQ(Slurp(best_outside), "precious\n");
  // No temporary is left behind by a refused write.
  for (const auto& entry : fs::directory_iterator(run / "checkpoints"))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace dronerl
