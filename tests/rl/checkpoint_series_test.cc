// A run's checkpoint series on a real disk: pruning deletes only the files this store wrote
// or adopted, never another run's (whatever their iteration); concurrent atomic writes of
// one path never collide on a temporary file.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/nn/network_options.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/a2c_options.h"
#include "common/rl/checkpoint.h"
#include "common/rl/training_state.h"

namespace dronerl {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  fs::path dir = fs::path(::testing::TempDir()) / ("dronerl_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

proto::Checkpoint Sample(int64_t iterations) {
  NetworkOptions net;
  net.hidden = {8};
  A2CLearner learner(net, A2COptions{}, ShapeFor(net, 4, 2), 1, 1000);
  EpisodeWindow window(2);
  TrainingCounters counters{iterations, 0, 0.0, 0.0};
  return MakeCheckpoint(learner, counters, window, "", "");
}

TEST(CheckpointSeries, PruningNeverDeletesAnotherRunsFiles) {
  const fs::path dir = FreshDir("series_foreign");
  {
    CheckpointStore other(dir, 5);
    other.Write(Sample(900), 900);  // an older run's, with a higher iteration
  }
  CheckpointStore store(dir, 2);
  for (int64_t it : {10, 20, 30}) store.Write(Sample(it), it);
  const auto files = store.List();
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "checkpoint-000000000900.pb");
  EXPECT_EQ(files[1].filename(), "checkpoint-000000000030.pb");
  EXPECT_EQ(files[2].filename(), "checkpoint-000000000020.pb");
}

TEST(CheckpointSeries, AResumedRunPrunesTheSeriesItAdopted) {
  const fs::path dir = FreshDir("series_adopt");
  {
    CheckpointStore first(dir, 2);
    for (int64_t it : {10, 20}) first.Write(Sample(it), it);
  }
  std::ofstream(dir / "checkpoint-000000000050.pb") << "a corrupt newer file, not resumed from";
  CheckpointStore resumed(dir, 2);
  resumed.AdoptSeries(20);
  resumed.Write(Sample(30), 30);
  const auto files = resumed.List();
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "checkpoint-000000000050.pb");
  EXPECT_EQ(files[1].filename(), "checkpoint-000000000030.pb");
  EXPECT_EQ(files[2].filename(), "checkpoint-000000000020.pb");
}

TEST(CheckpointSeries, ConcurrentWritesOfOnePathNeverCollide) {
  const fs::path dir = FreshDir("series_tmp");
  const fs::path path = dir / "endpoints.json";
  std::atomic<int> failures{0};
  auto writer = [&](char c) {
    for (int i = 0; i < 300; ++i) {
      try {
        WriteFileAtomically(path, std::string(4096, c));
      } catch (const std::exception&) {
        ++failures;
      }
    }
  };
  std::thread a(writer, 'a'), b(writer, 'b');
  a.join();
  b.join();
  EXPECT_EQ(failures.load(), 0);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  ASSERT_EQ(content.size(), 4096u);
  EXPECT_TRUE(content == std::string(4096, 'a') || content == std::string(4096, 'b'));
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u) << "a temporary file was left behind";
}

}  // namespace
}  // namespace dronerl
