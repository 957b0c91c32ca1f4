// A task result counts only when it comes from the worker the task was handed to, and only for
// that task's routes: a peer that never held the periodic check's task cannot file a 100% for
// it and pin best.pb (issue 25, item 5).
#include <gtest/gtest.h>

#include "learner/eval_scheduler.h"

namespace dronerl {
namespace {

wire::TaskResult ResultFor(const wire::Task& task, int outcome) {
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

EvalJobSpec PeriodicCheck(int routes) {
  EvalJobSpec spec;
  spec.agent = "policy";
  spec.route_set = "train";
  for (int i = 0; i < routes; ++i) spec.route_ids.push_back(i);
  return spec;
}

TEST(EvalResultHolder, AForgedResultFromAWorkerThatDoesNotHoldTheTaskIsRefused) {
  EvalScheduler scheduler(10, /*task_timeout_s=*/10.0);
  scheduler.Submit(PeriodicCheck(10), 0.0);
  const auto assigned = scheduler.Assign({1}, 0.0);  // worker 1 holds the only task
  ASSERT_EQ(assigned.size(), 1u);
  // Worker 2 (a peer that took no task) files every route as a success (outcome 1).
  EXPECT_FALSE(scheduler.OnResult(2, ResultFor(assigned[0].second, 1)).ok());
  EXPECT_TRUE(scheduler.TakeFinished().empty()) << "a forged result finished the check";
  EXPECT_TRUE(scheduler.busy(1));
  // The holder's own answer (every route a collision) is the one that counts.
  ASSERT_TRUE(scheduler.OnResult(1, ResultFor(assigned[0].second, 2)).ok());
  const auto done = scheduler.TakeFinished();
  ASSERT_EQ(done.size(), 1u);
  ASSERT_EQ(done[0].results.size(), 10u);
  for (const auto& r : done[0].results) EXPECT_EQ(r.outcome(), 2);
}

TEST(EvalResultHolder, AResultForAnotherTaskOfTheSameJobIsRefused) {
  EvalScheduler scheduler(5, /*task_timeout_s=*/10.0);
  scheduler.Submit(PeriodicCheck(10), 0.0);  // tasks 0 (routes 0-4) and 1 (routes 5-9)
  const auto assigned = scheduler.Assign({1, 2}, 0.0);
  ASSERT_EQ(assigned.size(), 2u);
  // Worker 1 holds task 0 and answers task 1 as well: refused; worker 2's answer counts.
  EXPECT_FALSE(scheduler.OnResult(assigned[0].first, ResultFor(assigned[1].second, 1)).ok());
  ASSERT_TRUE(scheduler.OnResult(assigned[1].first, ResultFor(assigned[1].second, 3)).ok());
  ASSERT_TRUE(scheduler.OnResult(assigned[0].first, ResultFor(assigned[0].second, 3)).ok());
  const auto done = scheduler.TakeFinished();
  ASSERT_EQ(done.size(), 1u);
  for (const auto& r : done[0].results) EXPECT_EQ(r.outcome(), 3);
}

}  // namespace
}  // namespace dronerl
