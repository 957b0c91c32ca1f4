// EvalScheduler's guarantees that every job ends: a task past its deadline, refused (an error
// result) or answered with a result that does not fit goes to another worker; a worker whose
// task ran late gets nothing new until it answers; after max_task_attempts tries the job
// fails with an error naming the task's routes.
#include <gtest/gtest.h>

#include "learner/eval_scheduler.h"

namespace dronerl {
namespace {

wire::TaskResult ResultFor(const wire::Task& task, int outcome = 1) {
  wire::TaskResult r;
  r.set_job_id(task.job_id());
  r.set_task_id(task.task_id());
  for (int id : task.route_ids()) {
    auto* route = r.add_results();
    route->set_route_id(id);
    route->set_outcome(outcome);
  }
  return r;
}

wire::TaskResult ErrorFor(const wire::Task& task) {
  wire::TaskResult r;
  r.set_job_id(task.job_id());
  r.set_task_id(task.task_id());
  r.set_error("refused: this worker is still running a task");
  return r;
}

EvalJobSpec Routes(std::vector<int> ids) {
  EvalJobSpec spec;
  spec.agent = "astar";
  spec.route_set = "train";
  spec.route_ids = std::move(ids);
  return spec;
}

TEST(EvalDeadline, ALateTaskGoesToAnotherWorkerAndTheLateOneWaitsUntilItAnswers) {
  EvalScheduler scheduler(10, /*task_timeout_s=*/5.0, /*max_task_attempts=*/3);
  scheduler.Submit(Routes({0, 1, 2}), 0.0);
  auto first = scheduler.Assign({1, 2}, 0.0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].first, 1u);
  scheduler.Expire(4.9);
  EXPECT_TRUE(scheduler.busy(1));  // not yet late
  scheduler.Expire(5.0);
  EXPECT_FALSE(scheduler.busy(1));
  auto second = scheduler.Assign({1, 2}, 5.0);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].first, 2u) << "the late worker must not get the task (or any) again";
  EXPECT_EQ(second[0].second.task_id(), first[0].second.task_id());
  // The late worker answers after all: its routes count, and it may take tasks again.
  EXPECT_TRUE(scheduler.OnResult(1, ResultFor(first[0].second, 2)).ok());
  // The job ended with that answer: the second worker's, for a finished job, is ignored.
  EXPECT_TRUE(scheduler.OnResult(2, ResultFor(second[0].second, 3)).ok());
  const auto done = scheduler.TakeFinished();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].error.empty()) << done[0].error;
  ASSERT_EQ(done[0].results.size(), 3u);
  EXPECT_EQ(done[0].results[0].outcome(), 2);
  EXPECT_EQ(done[0].tasks_retried, 1u);
  EXPECT_TRUE(scheduler.idle());
  scheduler.Submit(Routes({4}), 6.0);
  EXPECT_EQ(scheduler.Assign({1}, 6.0).size(), 1u);
}

TEST(EvalDeadline, RefusedAndMisfitTasksAreRetriedOnAnotherWorker) {
  EvalScheduler scheduler(10, 100.0, 3);
  scheduler.Submit(Routes({7, 8}), 0.0);
  auto a = scheduler.Assign({1, 2, 3}, 0.0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(scheduler.OnResult(a[0].first, ErrorFor(a[0].second)).ok());
  auto b = scheduler.Assign({1, 2, 3}, 1.0);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NE(b[0].first, a[0].first);
  wire::TaskResult misfit = ResultFor(b[0].second);
  misfit.mutable_results()->RemoveLast();
  EXPECT_FALSE(scheduler.OnResult(b[0].first, misfit).ok());  // counted as a bad message
  auto c = scheduler.Assign({1, 2, 3}, 2.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NE(c[0].first, a[0].first);
  EXPECT_NE(c[0].first, b[0].first);
  EXPECT_TRUE(scheduler.OnResult(c[0].first, ResultFor(c[0].second)).ok());
  const auto done = scheduler.TakeFinished();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].error.empty()) << done[0].error;
  EXPECT_EQ(done[0].results.size(), 2u);
  EXPECT_TRUE(scheduler.idle());
}

TEST(EvalDeadline, AJobFailsAfterMaxAttemptsNamingTheRoutes) {
  EvalScheduler scheduler(3, 100.0, 2);
  scheduler.Submit(Routes({10, 11, 12, 20}), 0.0);  // tasks {10,11,12} and {20}
  for (int round = 0; round < 2; ++round) {
    // One worker only: the retry may go back to it, since no other could take it.
    for (auto& [worker, task] : scheduler.Assign({1}, round)) {
      if (task.task_id() == 1) {
        EXPECT_TRUE(scheduler.OnResult(worker, ResultFor(task)).ok());
      } else {
        EXPECT_TRUE(scheduler.OnResult(worker, ErrorFor(task)).ok());
      }
    }
  }
  auto done = scheduler.TakeFinished();
  for (int i = 0; done.empty() && i < 4; ++i) {  // the second task may still be queued
    for (auto& [worker, task] : scheduler.Assign({1}, 3.0 + i))
      EXPECT_TRUE(scheduler.OnResult(worker, ErrorFor(task)).ok());
    done = scheduler.TakeFinished();
  }
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].results.empty());
  EXPECT_NE(done[0].error.find("train routes 10-12"), std::string::npos) << done[0].error;
  EXPECT_NE(done[0].error.find("failed 2 times"), std::string::npos) << done[0].error;
  EXPECT_NE(done[0].error.find("still running a task"), std::string::npos) << done[0].error;
  EXPECT_TRUE(scheduler.idle());
}

TEST(EvalDeadline, ASilentWorkerAloneFailsTheJobInsteadOfHangingIt) {
  EvalScheduler scheduler(10, 1.0, 2);
  scheduler.Submit(Routes({3, 5, 9}), 0.0);
  for (double t = 0; t < 10; t += 0.5) {
    scheduler.Expire(t);
    (void)scheduler.Assign({1, 2}, t);  // both take tasks and never answer
  }
  const auto done = scheduler.TakeFinished();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_NE(done[0].error.find("train routes 3,5,9"), std::string::npos) << done[0].error;
  EXPECT_NE(done[0].error.find("did not answer within 1 s"), std::string::npos) << done[0].error;
  EXPECT_TRUE(scheduler.idle());
}

}  // namespace
}  // namespace dronerl
