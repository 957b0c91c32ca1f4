// What an outside peer's evaluation jobs and a silent task holder may cost the learner
// (issue 25, items 3 and 4): jobs beyond eval.max_jobs_per_client, max_queued_jobs or
// max_queued_routes are refused at once with the reason; a job past eval.job_deadline_s is
// dropped; the periodic check goes ahead of queued jobs; a background task past
// eval.background_task_timeout_s goes to another worker (and, while training waits for the
// check, a second copy flies at once), and its silent holder lags for tasks.
#include <gtest/gtest.h>

#include "common/app/config.h"
#include "learner/pool_evaluation.h"

namespace dronerl {
namespace {

struct Sent {
  std::string to;
  wire::Envelope envelope;
};

Config SmokeConfig(const std::vector<std::string>& sets = {}) {
  return LoadConfig(std::string(DRONERL_SOURCE_DIR) + "/configs/smoke.yaml", sets);
}

wire::EvalJob OneRouteJob() {
  wire::EvalJob job;
  job.set_agent("astar");
  job.set_route_set("eval");
  job.add_route_ids(0);
  return job;
}

WorkerRecord& Ready(WorkerRegistry& registry, const std::string& routing_id, wire::Role role) {
  wire::Hello hello;
  hello.set_role(role);
  WorkerRecord& w = registry.Join(routing_id, hello, 2, 0);
  w.ready = true;
  return w;
}

TEST(EvalJobBounds, AFloodOfJobsFromOneClientIsRefusedAtOnceBeyondTheBound) {
  std::vector<Sent> sent;
  PoolEvaluation pool(SmokeConfig({"eval.max_jobs_per_client=4"}),
                      [&](const std::string& to, wire::Envelope& e) {
                        sent.push_back({to, e});
                      });
  for (int i = 0; i < 1000; ++i) pool.OnJobRequest("client-a", OneRouteJob(), {}, 0.0);
  EXPECT_EQ(pool.client_jobs(), 4u);
  ASSERT_EQ(sent.size(), 996u) << "every job beyond the bound is answered at once";
  EXPECT_NE(sent[0].envelope.eval_job_result().error().find("eval.max_jobs_per_client 4"),
            std::string::npos)
      << sent[0].envelope.eval_job_result().error();
  EXPECT_EQ(pool.jobs_refused(), 996u);
  // Another client may still queue, up to the bound in all.
  pool.OnJobRequest("client-b", OneRouteJob(), {}, 0.0);
  EXPECT_EQ(pool.client_jobs(), 5u);
}

TEST(EvalJobBounds, JobsAndRoutesInAllAreBoundedAcrossClients) {
  std::vector<Sent> sent;
  PoolEvaluation pool(SmokeConfig({"eval.max_queued_jobs=3", "eval.max_queued_routes=25"}),
                      [&](const std::string& to, wire::Envelope& e) {
                        sent.push_back({to, e});
                      });
  for (int c = 0; c < 10; ++c) pool.OnJobRequest("c" + std::to_string(c), OneRouteJob(), {}, 0.0);
  EXPECT_EQ(pool.client_jobs(), 3u);
  ASSERT_EQ(sent.size(), 7u);
  EXPECT_NE(sent[0].envelope.eval_job_result().error().find("eval.max_queued_jobs 3"),
            std::string::npos);
  wire::EvalJob big = OneRouteJob();
  for (int i = 1; i < 23; ++i) big.add_route_ids(i % 50);  // 23 routes + 3 queued > 25
  PoolEvaluation routes(SmokeConfig({"eval.max_queued_routes=25"}),
                        [&](const std::string& to, wire::Envelope& e) {
                          sent.push_back({to, e});
                        });
  routes.OnJobRequest("c", OneRouteJob(), {}, 0.0);
  routes.OnJobRequest("c", OneRouteJob(), {}, 0.0);
  routes.OnJobRequest("c", OneRouteJob(), {}, 0.0);
  sent.clear();
  routes.OnJobRequest("d", big, {}, 0.0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_NE(sent[0].envelope.eval_job_result().error().find("eval.max_queued_routes 25"),
            std::string::npos)
      << sent[0].envelope.eval_job_result().error();
}

TEST(EvalJobBounds, AJobPastItsDeadlineIsDroppedWithAReply) {
  std::vector<Sent> sent;
  PoolEvaluation pool(SmokeConfig({"eval.job_deadline_s=30"}),
                      [&](const std::string& to, wire::Envelope& e) {
                        sent.push_back({to, e});
                      });
  WorkerRegistry registry;  // no worker: the job can never fly
  pool.OnJobRequest("gone-client", OneRouteJob(), {}, 0.0);
  (void)pool.Tick(registry, /*training=*/true, 29.0);
  EXPECT_TRUE(sent.empty());
  (void)pool.Tick(registry, /*training=*/true, 30.0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].to, "gone-client");
  EXPECT_NE(sent[0].envelope.eval_job_result().error().find("eval.job_deadline_s"),
            std::string::npos);
  EXPECT_EQ(pool.client_jobs(), 0u);
  for (int i = 0; i < 4; ++i) pool.OnJobRequest("gone-client", OneRouteJob(), {}, 31.0);
  EXPECT_EQ(pool.client_jobs(), 4u) << "the dropped job no longer counts for its client";
}

TEST(EvalJobBounds, ThePeriodicCheckGoesAheadOfQueuedJobs) {
  EvalScheduler scheduler(10);
  EvalJobSpec outside;
  outside.agent = "astar";
  outside.client = "c";
  for (int i = 0; i < 50; ++i) outside.route_ids.push_back(i);
  scheduler.Submit(outside, 0.0);
  EvalJobSpec check = outside;
  check.client.clear();
  const uint64_t check_id = scheduler.Submit(check, 0.0, /*ahead=*/true);
  const auto assigned = scheduler.Assign({1, 2}, 0.0);
  ASSERT_EQ(assigned.size(), 2u);
  EXPECT_EQ(assigned[0].second.job_id(), check_id);
  EXPECT_EQ(assigned[1].second.job_id(), check_id);
}

TEST(EvalJobBounds, ASilentHolderOfABackgroundTaskLosesItAndLagsForTasks) {
  std::vector<Sent> sent;
  PoolEvaluation pool(SmokeConfig({"eval.every_iters=10", "eval.routes_during_training=10",
                                   "eval.background_task_timeout_s=5"}),
                      [&](const std::string& to, wire::Envelope& e) {
                        sent.push_back({to, e});
                      });
  WorkerRegistry registry;
  Ready(registry, "silent", wire::ROLE_ANY);  // id 1: takes the task, never answers
  WorkerRecord& real = Ready(registry, "real", wire::ROLE_TRAIN);  // id 2
  pool.OnIteration(10);
  wire::Weights weights;
  ASSERT_TRUE(pool.StartIfDue(weights, registry, 0.0));
  (void)pool.Tick(registry, true, 0.0);
  ASSERT_EQ(sent.size(), 1u);  // one task of 10 routes, to the first worker
  EXPECT_EQ(sent[0].to, "silent");
  EXPECT_TRUE(sent[0].envelope.task().background());
  sent.clear();
  (void)pool.Tick(registry, true, 4.9);
  EXPECT_TRUE(sent.empty());
  (void)pool.Tick(registry, true, 5.0);  // past its deadline: to the real worker
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].to, "real");
  EXPECT_TRUE(registry.Find(1)->task_lagging);
  EXPECT_EQ(registry.Find(1)->tasks_expired, 1u);
  wire::TaskResult result;
  result.set_job_id(sent[0].envelope.task().job_id());
  result.set_task_id(sent[0].envelope.task().task_id());
  for (int id : sent[0].envelope.task().route_ids()) {
    auto* r = result.add_results();
    r->set_route_id(id);
    r->set_outcome(1);
  }
  ASSERT_TRUE(pool.OnTaskResult(real, result).ok());
  EXPECT_TRUE(pool.Tick(registry, true, 5.1).has_value()) << "the check did not finish";
  EXPECT_FALSE(pool.checking());
  // The next check goes to the real worker only: the silent one lags for tasks.
  sent.clear();
  pool.OnIteration(20);
  ASSERT_TRUE(pool.StartIfDue(weights, registry, 6.0));
  (void)pool.Tick(registry, true, 6.0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].to, "real");
}

TEST(EvalJobBounds, WhenEveryWorkerLagsForTasksTheyStillGetTheCheck) {
  std::vector<Sent> sent;
  PoolEvaluation pool(SmokeConfig({"eval.every_iters=10", "eval.routes_during_training=10",
                                   "eval.background_task_timeout_s=5"}),
                      [&](const std::string& to, wire::Envelope& e) {
                        sent.push_back({to, e});
                      });
  WorkerRegistry registry;
  Ready(registry, "slow", wire::ROLE_TRAIN).task_lagging = true;  // the only worker
  pool.OnIteration(10);
  ASSERT_TRUE(pool.StartIfDue(wire::Weights(), registry, 0.0));
  (void)pool.Tick(registry, true, 0.0);
  ASSERT_EQ(sent.size(), 1u) << "the check went to nobody";
  EXPECT_EQ(sent[0].to, "slow");
}

TEST(EvalJobBounds, WhileTrainingWaitsForACheckItsTaskInFlightFliesASecondTime) {
  std::vector<Sent> sent;
  PoolEvaluation pool(SmokeConfig({"eval.every_iters=10", "eval.routes_during_training=10",
                                   "eval.background_task_timeout_s=100"}),
                      [&](const std::string& to, wire::Envelope& e) {
                        sent.push_back({to, e});
                      });
  WorkerRegistry registry;
  Ready(registry, "silent", wire::ROLE_ANY);
  WorkerRecord& real = Ready(registry, "real", wire::ROLE_TRAIN);
  pool.OnIteration(10);
  wire::Weights weights;
  ASSERT_TRUE(pool.StartIfDue(weights, registry, 0.0));
  (void)pool.Tick(registry, true, 0.0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].to, "silent");
  sent.clear();
  pool.OnIteration(20);  // the next check is due: training waits for this one
  EXPECT_TRUE(pool.pauses_training());
  (void)pool.Tick(registry, true, 0.1);
  ASSERT_EQ(sent.size(), 1u) << "no second copy for the idle worker";
  EXPECT_EQ(sent[0].to, "real");
  wire::TaskResult result;
  result.set_job_id(sent[0].envelope.task().job_id());
  result.set_task_id(sent[0].envelope.task().task_id());
  for (int id : sent[0].envelope.task().route_ids()) {
    auto* r = result.add_results();
    r->set_route_id(id);
    r->set_outcome(2);
  }
  ASSERT_TRUE(pool.OnTaskResult(real, result).ok());
  EXPECT_TRUE(pool.Tick(registry, true, 0.2).has_value());
  ASSERT_TRUE(pool.StartIfDue(weights, registry, 0.2)) << "the due check could not start";
  EXPECT_FALSE(pool.pauses_training());
  // The silent one still holds the first check's task: busy for the new check, and lagging
  // for tasks once that task's deadline (100 s) has passed.
  sent.clear();
  (void)pool.Tick(registry, true, 50.0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].to, "real");
  EXPECT_FALSE(registry.Find(1)->task_lagging);
  (void)pool.Tick(registry, true, 100.0);
  EXPECT_TRUE(registry.Find(1)->task_lagging);
}

}  // namespace
}  // namespace dronerl
