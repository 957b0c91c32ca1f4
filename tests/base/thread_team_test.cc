// ThreadTeam: every task runs exactly once, on any team size; exceptions come back to the
// caller; an idle team sleeps (no task runs outside ForEach).
#include "common/base/thread_team.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace dronerl {
namespace {

TEST(ThreadTeamTest, EveryTaskRunsOnceWhateverTheTeamSize) {
  for (int threads : {1, 2, 3}) {
    ThreadTeam team(threads);
    EXPECT_EQ(team.size(), threads);
    for (int count : {0, 1, 2, 7, 100}) {
      std::vector<std::atomic<int>> runs(static_cast<size_t>(count));
      for (int round = 0; round < 20; ++round) {
        const ThreadTeam::Burst burst(team);
        team.ForEach(count, [&](int i) { runs[static_cast<size_t>(i)].fetch_add(1); });
        team.ForEach(count, [&](int i) { runs[static_cast<size_t>(i)].fetch_add(1); });
      }
      for (const auto& r : runs) EXPECT_EQ(r.load(), 40) << threads << " threads, " << count;
    }
  }
}

TEST(ThreadTeamTest, AnExceptionReachesTheCallerAndTheTeamGoesOn) {
  ThreadTeam team(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(team.ForEach(8,
                            [&](int i) {
                              ran.fetch_add(1);
                              if (i == 5) throw std::runtime_error("task 5");
                            }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 8);  // the other tasks still ran
  std::atomic<int> after{0};
  team.ForEach(4, [&](int) { after.fetch_add(1); });
  EXPECT_EQ(after.load(), 4);
}

TEST(ThreadTeamTest, ZeroMeansOnePerHardwareThread) {
  EXPECT_GE(ThreadTeam::Resolve(0), 1);
  EXPECT_EQ(ThreadTeam::Resolve(3), 3);
  EXPECT_THROW(ThreadTeam(-1), std::invalid_argument);
}

}  // namespace
}  // namespace dronerl
