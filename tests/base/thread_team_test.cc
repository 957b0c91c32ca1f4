// ThreadTeam: every task runs exactly once, on any team size; exceptions come back to the
// caller; an idle team sleeps (no task runs outside ForEach).
#include "common/base/thread_team.h"

#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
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

// Zero threads means the cores this process may use: Slurm's --cpus-per-task when the job
// step says so, else the affinity mask (what `taskset` or a cpuset leaves it).
TEST(ThreadTeamTest, AvailableCoresFollowSlurmThenTheAffinityMask) {
  const char* saved = std::getenv("SLURM_CPUS_PER_TASK");
  const std::string restore = saved ? saved : "";
  cpu_set_t mask;
  ASSERT_EQ(sched_getaffinity(0, sizeof mask, &mask), 0);
  ::unsetenv("SLURM_CPUS_PER_TASK");
  EXPECT_EQ(ThreadTeam::AvailableCores(), CPU_COUNT(&mask));
  ::setenv("SLURM_CPUS_PER_TASK", "7", 1);
  EXPECT_EQ(ThreadTeam::AvailableCores(), 7);
  EXPECT_EQ(ThreadTeam::Resolve(0), 7);
  EXPECT_EQ(ThreadTeam(0).size(), 7);
  ::setenv("SLURM_CPUS_PER_TASK", "7(x2)", 1);  // not a plain count: the mask decides
  EXPECT_EQ(ThreadTeam::AvailableCores(), CPU_COUNT(&mask));
  // A mask of one CPU, set on this thread only (a thread's mask is its own).
  std::thread([] {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(sched_getcpu(), &one);
    ::unsetenv("SLURM_CPUS_PER_TASK");
    ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
    EXPECT_EQ(ThreadTeam::AvailableCores(), 1);
  }).join();
  if (saved) {
    ::setenv("SLURM_CPUS_PER_TASK", restore.c_str(), 1);
  } else {
    ::unsetenv("SLURM_CPUS_PER_TASK");
  }
}

}  // namespace
}  // namespace dronerl
