// RunThisThreadAtIdlePriority lowers only the calling thread, and threads it starts inherit
// the idle policy (FlyRoutes' threads of a background task).
#include "common/base/idle_priority.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <thread>

namespace dronerl {
namespace {

int PolicyOfThisThread() {
  int policy = -1;
  sched_param param{};
  EXPECT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
  return policy;
}

TEST(IdlePriority, LowersTheCallingThreadAndTheThreadsItStarts) {
  const int before = PolicyOfThisThread();
  ASSERT_NE(before, SCHED_IDLE);
  int lowered = -1, child = -1;
  std::thread background([&] {
    ASSERT_TRUE(RunThisThreadAtIdlePriority());
    lowered = PolicyOfThisThread();
    std::thread grandchild([&] { child = PolicyOfThisThread(); });
    grandchild.join();
  });
  background.join();
  EXPECT_EQ(lowered, SCHED_IDLE);
  EXPECT_EQ(child, SCHED_IDLE);
  EXPECT_EQ(PolicyOfThisThread(), before);  // the caller's own thread is untouched
}

}  // namespace
}  // namespace dronerl
