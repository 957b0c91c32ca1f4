// Evaluation on the pool with real processes on loopback: pool results equal `dronerl eval
// --local` for the same routes and checkpoint; a worker killed (kill -9) mid-job loses and
// double-counts no route; an eval-role worker does not stall training and the periodic
// evaluation lands in metrics.csv. Plus the scheduler's bookkeeping in one process.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "common/sim/env_factory.h"
#include "common/wire/eval_wire.h"
#include "learner/eval_scheduler.h"
#include "tests/system/dist_harness.h"
#include "tools/pool_eval_client.h"
#include "worker/task_runner.h"

namespace dronerl {
namespace {

using testing::BinPath;
using testing::ConfigPath;
using testing::LocalCluster;
using testing::ReadFile;
using testing::TempDir;
using testing::WaitFor;

// The report JSON without its wall-clock fields (the evaluation's and the A* planner's search
// times), the only ones that may differ between runs.
std::string WithoutWallTime(std::string json) {
  for (const char* key : {"\"wall_s\"", "\"plan_ms_mean\"", "\"plan_ms_max\""}) {
    const auto at = json.find(key);
    if (at == std::string::npos) continue;
    const auto end = json.find_first_of(",}", at);
    json.erase(at, end - at);
  }
  return json;
}

std::vector<std::string> ServingSets() {
  auto sets = testing::FastClusterSets();
  sets.insert(sets.end(), {"cluster.serve_after_training=true", "train.total_env_steps=1000"});
  return sets;
}

// A learner on smoke.yaml that trains briefly, then serves with `workers` train-role workers.
void StartServingCluster(LocalCluster& cluster, int workers,
                         const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = ServingSets();
  sets.insert(sets.end(), extra.begin(), extra.end());
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  for (int i = 0; i < workers; ++i) cluster.StartWorker(2);
  ASSERT_TRUE(WaitFor(
      [&] {
        const auto s = cluster.Status();
        return s.state() == "serving" && static_cast<int>(s.workers_alive()) == workers;
      },
      30000))
      << cluster.LearnerLog();
}

int RunDronerl(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {BinPath("dronerl")};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess child(argv, log);
  return child.Wait(60000).value_or(-1);
}

TEST(PoolEval, PoolEqualsLocalForTheSameRoutesAndCheckpoint) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  StartServingCluster(cluster, 2);
  const std::string checkpoint = cluster.Status().last_checkpoint();
  ASSERT_FALSE(checkpoint.empty());
  for (const std::string agent : {"policy", "astar"}) {
    const std::string count = agent == "policy" ? "24" : "4";
    const std::vector<std::string> common = {
        "eval", "--agent", agent, "--checkpoint", checkpoint, "--routes", "eval", "--count", count};
    auto pool = common, local = common;
    pool.insert(pool.end(), {"--learner", cluster.control(), "--json", dir / (agent + "_pool.json"),
                             "--csv", dir / (agent + "_pool.csv"), "--timeout-s", "60"});
    local.insert(local.end(), {"--local", "--json", dir / (agent + "_local.json"), "--csv",
                               dir / (agent + "_local.csv")});
    ASSERT_EQ(RunDronerl(pool, dir / "pool.out"), 0) << ReadFile(dir / "pool.out");
    ASSERT_EQ(RunDronerl(local, dir / "local.out"), 0) << ReadFile(dir / "local.out");
    // Progress lines (not a terminal: one per tenth of the way), from the learner's
    // EvalJobProgress messages for the pool, from the flying threads locally.
    const std::string pool_out = ReadFile(dir / "pool.out"),
                      local_out = ReadFile(dir / "local.out");
    std::string all = count, pool_line = "eval ", local_line = "eval ";
    all.append("/").append(count).append(" routes");
    pool_line.append(agent).append(" (pool): ").append(all);
    local_line.append(agent).append(": ").append(all);
    EXPECT_NE(pool_out.find(pool_line), std::string::npos) << pool_out;
    // Tasks of 10 routes on 2 workers: the third task is assigned only after a first result
    // came in, so at least one partial count (10, or 20 when two results share a poll)
    // reaches the client before the job ends.
    if (agent == "policy") {
      EXPECT_TRUE(pool_out.find("eval policy (pool): 10/24 routes") != std::string::npos ||
                  pool_out.find("eval policy (pool): 20/24 routes") != std::string::npos)
          << pool_out;
    }
    EXPECT_NE(local_out.find(local_line), std::string::npos) << local_out;
    const std::string pool_csv = ReadFile(dir / (agent + "_pool.csv"));
    EXPECT_GT(std::count(pool_csv.begin(), pool_csv.end(), '\n'), std::stoi(count)) << agent;
    EXPECT_EQ(pool_csv, ReadFile(dir / (agent + "_local.csv"))) << agent;
    EXPECT_EQ(WithoutWallTime(ReadFile(dir / (agent + "_pool.json"))),
              WithoutWallTime(ReadFile(dir / (agent + "_local.json"))))
        << agent;
  }
  EXPECT_NE(cluster.LearnerLog().find("evaluation job 2 done"), std::string::npos);
}

// A recurrent policy: each task's routes are flown with the actor's state zeroed per route,
// on the pool as in this process, so both give the same per-route results.
TEST(PoolEval, ARecurrentPolicyFliesTheSameOnThePoolAndLocally) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  StartServingCluster(cluster, 2,
                      {"network.hidden=[32]", "network.recurrent.kind=gru",
                       "network.recurrent.size=16", "train.total_env_steps=4000"});
  const std::string checkpoint = cluster.Status().last_checkpoint();
  ASSERT_FALSE(checkpoint.empty());
  const std::vector<std::string> common = {
      "eval", "--agent", "policy", "--checkpoint", checkpoint, "--routes", "eval", "--count", "50"};
  auto pool = common, local = common;
  pool.insert(pool.end(),
              {"--learner", cluster.control(), "--csv", dir / "pool.csv", "--timeout-s", "60"});
  local.insert(local.end(), {"--local", "--csv", dir / "local.csv"});
  ASSERT_EQ(RunDronerl(pool, dir / "pool.out"), 0) << ReadFile(dir / "pool.out");
  ASSERT_EQ(RunDronerl(local, dir / "local.out"), 0) << ReadFile(dir / "local.out");
  const std::string pool_csv = ReadFile(dir / "pool.csv");
  EXPECT_GT(std::count(pool_csv.begin(), pool_csv.end(), '\n'), 50);
  EXPECT_EQ(pool_csv, ReadFile(dir / "local.csv"));
}

// A swarm (env.swarm.drones): the pool's tasks hold whole groups of routes, so its workers fly
// the same swarms as this process, for the policy and for A* (50 routes: 12 groups of 4 and a
// group of 2).
TEST(PoolEval, ASwarmFliesTheSameSwarmsOnThePoolAndLocally) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  StartServingCluster(
      cluster, 2, {"env.swarm.drones=4", "env.sensors.neighbours=2", "train.total_env_steps=4000"});
  const std::string checkpoint = cluster.Status().last_checkpoint();
  ASSERT_FALSE(checkpoint.empty());
  for (const std::string agent : {"policy", "astar"}) {
    SCOPED_TRACE(agent);
    std::vector<std::string> common = {"eval", "--agent", agent, "--routes",
                                       "eval", "--count", "50"};
    if (agent == "policy") common.insert(common.end(), {"--checkpoint", checkpoint});
    auto pool = common, local = common;
    pool.insert(pool.end(), {"--learner", cluster.control(), "--csv", dir / (agent + "_pool.csv"),
                             "--timeout-s", "60"});
    local.insert(local.end(), {"--local", "--csv", dir / (agent + "_local.csv"), "--config",
                               ConfigPath("smoke.yaml"), "--set", "env.swarm.drones=4", "--set",
                               "env.sensors.neighbours=2"});
    ASSERT_EQ(RunDronerl(pool, dir / "pool.out"), 0) << ReadFile(dir / "pool.out");
    ASSERT_EQ(RunDronerl(local, dir / "local.out"), 0) << ReadFile(dir / "local.out");
    const std::string pool_csv = ReadFile(dir / (agent + "_pool.csv"));
    EXPECT_GT(std::count(pool_csv.begin(), pool_csv.end(), '\n'), 50);
    // The route CSV holds no wall-clock figure: A*'s rows are equal too.
    EXPECT_EQ(pool_csv, ReadFile(dir / (agent + "_local.csv")));
  }
}

// eval.sample_actions: the policy draws its actions, seeded per route, so the pool's workers fly
// each route as this process does; the flights are not the greedy ones, and the JSON says so.
TEST(PoolEval, SampledActionsFlyTheSameOnThePoolAndLocally) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  StartServingCluster(cluster, 1);
  const std::string checkpoint = cluster.Status().last_checkpoint();
  ASSERT_FALSE(checkpoint.empty());
  const std::vector<std::string> common = {
      "eval", "--agent", "policy", "--checkpoint", checkpoint, "--routes", "eval", "--count", "20"};
  auto pool = common, sampled = common, greedy = common;
  pool.insert(pool.end(),
              {"--learner", cluster.control(), "--timeout-s", "60", "--set",
               "eval.sample_actions=true", "--csv", dir / "pool.csv", "--json", dir / "pool.json"});
  sampled.insert(sampled.end(), {"--local", "--set", "eval.sample_actions=true", "--csv",
                                 dir / "sampled.csv", "--json", dir / "sampled.json"});
  greedy.insert(greedy.end(),
                {"--local", "--csv", dir / "greedy.csv", "--json", dir / "greedy.json"});
  ASSERT_EQ(RunDronerl(pool, dir / "pool.out"), 0) << ReadFile(dir / "pool.out");
  ASSERT_EQ(RunDronerl(sampled, dir / "sampled.out"), 0) << ReadFile(dir / "sampled.out");
  ASSERT_EQ(RunDronerl(greedy, dir / "greedy.out"), 0) << ReadFile(dir / "greedy.out");
  EXPECT_EQ(ReadFile(dir / "pool.csv"), ReadFile(dir / "sampled.csv"));
  EXPECT_NE(ReadFile(dir / "sampled.csv"), ReadFile(dir / "greedy.csv"));
  EXPECT_EQ(WithoutWallTime(ReadFile(dir / "pool.json")),
            WithoutWallTime(ReadFile(dir / "sampled.json")));
  EXPECT_NE(ReadFile(dir / "sampled.json").find("\"sample_actions\": true"), std::string::npos);
  EXPECT_EQ(ReadFile(dir / "greedy.json").find("sample_actions"), std::string::npos);
}

// --towns flies each town's own routes, here and on the pool alike; the JSON has each town
// and the pooled figures. Held-out seeds (1,000,000 up) need no training config of their own.
TEST(PoolEval, TownSweepIsTheSameLocallyAndOnThePool) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  StartServingCluster(cluster, 2);
  const std::string checkpoint = cluster.Status().last_checkpoint();
  const std::vector<std::string> common = {"eval",           "--agent", "policy", "--checkpoint",
                                           checkpoint,       "--count", "6",      "--towns",
                                           "1000000-1000002"};
  auto pool = common, local = common;
  pool.insert(pool.end(), {"--learner", cluster.control(), "--json", dir / "pool.json"});
  local.insert(local.end(), {"--local", "--json", dir / "local.json"});
  ASSERT_EQ(RunDronerl(pool, dir / "pool.out"), 0) << ReadFile(dir / "pool.out");
  ASSERT_EQ(RunDronerl(local, dir / "local.out"), 0) << ReadFile(dir / "local.out");
  const std::string json = ReadFile(dir / "local.json");
  for (const char* key : {"\"towns\"", "\"seed\": 1000000", "\"seed\": 1000002",
                          "\"worst_town_reached_pct\"", "\"reached_pct\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  EXPECT_EQ(json.find("\"seed\": 1000003"), std::string::npos);
  EXPECT_NE(json.find("\"routes\": 18"), std::string::npos) << json;  // pooled: 3 x 6
  // Without the wall-time fields (the pooled and per-town ones), the two are equal.
  auto strip = [](std::string s) {
    for (std::string prev; prev != s;) {
      prev = s;
      s = WithoutWallTime(s);
    }
    return s;
  };
  EXPECT_EQ(strip(ReadFile(dir / "pool.json")), strip(json));
  // A bad range is refused with a clear message.
  auto bad = common;
  bad.back() = "7-3";
  bad.insert(bad.end(), {"--local"});
  EXPECT_NE(RunDronerl(bad, dir / "bad.out"), 0);
  EXPECT_NE(ReadFile(dir / "bad.out").find("below the first"), std::string::npos)
      << ReadFile(dir / "bad.out");
}

TEST(PoolEval, AKilledWorkersRoutesAreFlownOnceByAnother) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  StartServingCluster(cluster, 2);
  wire::EvalJob job;
  job.set_agent("astar");
  job.set_route_set("eval");
  for (int id = 0; id < 20; ++id) job.add_route_ids(id);  // two tasks: one per worker
  PoolEvalAnswer answer;
  std::string failure;
  // Worker 0, frozen but still live (its last heartbeat is within the liveness window), is
  // handed one of the two tasks and cannot finish it however fast A* flies; it is killed
  // before the learner would miss its heartbeats.
  cluster.worker(0).Signal(SIGSTOP);
  std::thread client([&] {
    try {
      answer = RunPoolEvaluation(cluster.control(), job, 60000);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // both tasks are handed out
  cluster.worker(0).Signal(SIGKILL);
  client.join();
  ASSERT_TRUE(failure.empty()) << failure << "\n" << cluster.LearnerLog();
  EXPECT_EQ(answer.tasks_reassigned, 1u) << cluster.LearnerLog();
  ASSERT_EQ(answer.results.size(), 20u);
  // Each route once, in order, and what one process flies for it.
  const Config config = LoadConfig(ConfigPath("smoke.yaml"));
  wire::Task task;
  task.set_agent("astar");
  task.set_route_set("eval");
  task.mutable_route_ids()->CopyFrom(job.route_ids());
  const wire::TaskResult local = RunTask(task, SharedWorld(config.env), config, 2);
  ASSERT_TRUE(local.error().empty()) << local.error();
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(answer.results[i].route, i);
    EXPECT_EQ(static_cast<int>(answer.results[i].outcome), local.results(i).outcome()) << i;
    EXPECT_EQ(answer.results[i].steps, local.results(i).steps()) << i;
    EXPECT_EQ(answer.results[i].path_length_m, local.results(i).path_length_m()) << i;
  }
}

TEST(PoolEval, AnEvalWorkerDoesNotStallTrainingAndFeedsMetrics) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  auto sets = testing::FastClusterSets();
  sets.insert(sets.end(), {"train.total_env_steps=20000", "eval.every_iters=100",
                           "eval.routes_during_training=20", "train.log_every_s=0.2"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  // The eval worker first, ready (it has heartbeated) before training starts.
  cluster.StartWorker(2, "eval");
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().workers_size() == 1; }, 10000));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  cluster.StartWorker(2, "train");
  ASSERT_EQ(cluster.learner().Wait(60000), 0) << cluster.LearnerLog();
  const std::string log = cluster.LearnerLog();
  EXPECT_EQ(log.find("lagging"), std::string::npos) << log;
  EXPECT_NE(log.find("role eval"), std::string::npos) << log;
  // The periodic evaluation flew on the eval worker (a pool job), not in the learner.
  EXPECT_NE(log.find("periodic evaluation (pool job 1): 20 routes"), std::string::npos) << log;
  // metrics.csv: the header's last column, and at least one row with a value in it.
  std::ifstream metrics(dir / "run/metrics.csv");
  std::string header, line;
  std::getline(metrics, header);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "eval_success_rate");
  int with_eval = 0, rows = 0;
  while (std::getline(metrics, line)) {
    ++rows;
    with_eval += line.back() != ',';
  }
  EXPECT_GE(with_eval, 1) << ReadFile(dir / "run/metrics.csv");
  EXPECT_GT(rows, with_eval);
  // The periodic check flies training routes and keeps the best policy as best.pb: a whole
  // checkpoint of an iteration it evaluated.
  EXPECT_NE(log.find("on the training routes at iteration"), std::string::npos) << log;
  proto::Checkpoint best;
  ASSERT_TRUE(ReadCheckpointFile(dir / "run/checkpoints/best.pb", &best).ok());
  EXPECT_EQ(best.counters().iterations() % 100, 0);
  EXPECT_GT(best.weights().params_size(), 0);
}

// With training workers only, the periodic check flies on them beside training (background
// tasks at idle priority), not in a learner thread: nobody lags, metrics.csv gets the rate,
// best.pb is written, and no check is skipped, the last one included.
TEST(PoolEval, WithoutEvalWorkersTheCheckFliesOnTheTrainersBesideTraining) {
  TempDir dir;
  LocalCluster cluster(dir / "run");
  std::filesystem::create_directories(dir / "run");
  auto sets = testing::FastClusterSets();
  sets.insert(sets.end(),
              {"train.total_env_steps=20000", "eval.every_iters=100",
               "eval.routes_during_training=20", "train.log_every_s=0.2", "cluster.min_workers=2"});
  cluster.StartLearner(ConfigPath("smoke.yaml"), sets);
  cluster.StartWorker(2, "train");
  cluster.StartWorker(2, "train");
  ASSERT_EQ(cluster.learner().Wait(60000), 0) << cluster.LearnerLog();
  const std::string log = cluster.LearnerLog();
  EXPECT_EQ(log.find("lagging"), std::string::npos) << log;
  EXPECT_NE(log.find("periodic evaluation (beside training, check 1): 20 routes"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("on 2 workers"), std::string::npos) << log;
  EXPECT_EQ(log.find("periodic evaluation (in the learner)"), std::string::npos) << log;
  // 20000 steps / (2 x 2 envs x 5 steps) = 1000 iterations: ten checks, the one at the last
  // iteration landing before the learner stops.
  EXPECT_NE(log.find("beside training, check 10)"), std::string::npos) << log;
  EXPECT_EQ(log.find("check 11)"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::exists(dir / "run/checkpoints/best.pb"));
  proto::Checkpoint best;
  ASSERT_TRUE(ReadCheckpointFile(dir / "run/checkpoints/best.pb", &best).ok());
  EXPECT_EQ(best.counters().iterations() % 100, 0);
}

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

TEST(EvalScheduler, ReportsProgressOfUnfinishedJobs) {
  EvalScheduler scheduler(2);
  EvalJobSpec spec;
  spec.agent = "astar";
  spec.client = "client-1";
  spec.route_ids = {1, 2, 3, 4, 5};  // tasks of 2, 2, 1
  const uint64_t job = scheduler.Submit(spec, 0.0);
  EXPECT_TRUE(scheduler.TakeProgress().empty());
  auto assigned = scheduler.Assign({1, 2, 3}, 0.0);
  ASSERT_EQ(assigned.size(), 3u);
  ASSERT_TRUE(scheduler.OnResult(1, ResultFor(assigned[0].second, 1)).ok());
  auto progress = scheduler.TakeProgress();
  ASSERT_EQ(progress.size(), 1u);
  EXPECT_EQ(progress[0].job_id, job);
  EXPECT_EQ(progress[0].client, "client-1");
  EXPECT_EQ(progress[0].routes_done, 2u);
  EXPECT_EQ(progress[0].routes_total, 5u);
  EXPECT_TRUE(scheduler.TakeProgress().empty());  // nothing new
  // Answered already: worker 1 holds the task no more, so a second answer is refused.
  EXPECT_FALSE(scheduler.OnResult(1, ResultFor(assigned[0].second, 1)).ok());
  EXPECT_TRUE(scheduler.TakeProgress().empty());
  ASSERT_TRUE(scheduler.OnResult(2, ResultFor(assigned[1].second, 1)).ok());
  ASSERT_TRUE(scheduler.OnResult(3, ResultFor(assigned[2].second, 1)).ok());
  EXPECT_TRUE(scheduler.TakeProgress().empty());  // finished: the result says the rest
  EXPECT_EQ(scheduler.TakeFinished().size(), 1u);
}

TEST(EvalScheduler, EachRouteOnceThroughLossAndDuplicates) {
  EvalScheduler scheduler(3);
  EvalJobSpec spec;
  spec.agent = "astar";
  spec.route_ids = {5, 6, 7, 8, 9, 10, 11};  // tasks of 3, 3, 1
  const uint64_t job = scheduler.Submit(spec, 0.0);
  auto assigned = scheduler.Assign({1, 2}, 0.0);
  ASSERT_EQ(assigned.size(), 2u);
  EXPECT_EQ(assigned[0].second.route_ids_size(), 3);
  scheduler.OnWorkerLost(1);  // its task goes back to the front
  auto again = scheduler.Assign({2, 3}, 0.0);
  ASSERT_EQ(again.size(), 1u);  // worker 2 is still busy
  EXPECT_EQ(again[0].first, 3u);
  EXPECT_EQ(again[0].second.task_id(), assigned[0].second.task_id());
  EXPECT_TRUE(scheduler.OnResult(2, ResultFor(assigned[1].second, 1)).ok());
  EXPECT_TRUE(scheduler.OnResult(3, ResultFor(again[0].second, 2)).ok());
  // The lost worker answers after all: it holds the task no more, so it is refused.
  EXPECT_FALSE(scheduler.OnResult(1, ResultFor(assigned[0].second, 4)).ok());
  auto last = scheduler.Assign({1}, 0.0);
  ASSERT_EQ(last.size(), 1u);
  wire::TaskResult wrong = ResultFor(last[0].second, 1);
  wrong.mutable_results(0)->set_route_id(99);
  EXPECT_FALSE(scheduler.OnResult(1, wrong).ok());  // a route the task does not have
  last = scheduler.Assign({1}, 0.0);                // tried again
  ASSERT_EQ(last.size(), 1u);
  EXPECT_TRUE(scheduler.OnResult(1, ResultFor(last[0].second, 1)).ok());
  // Worker 2 answers again a task it finished: refused, the route counted once.
  EXPECT_FALSE(scheduler.OnResult(2, ResultFor(assigned[1].second, 4)).ok());
  const auto done = scheduler.TakeFinished();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].job_id, job);
  ASSERT_EQ(done[0].results.size(), 7u);
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(done[0].results[i].route_id(), spec.route_ids[i]);
  EXPECT_EQ(done[0].results[0].outcome(), 2);  // from worker 3, not the late worker 1
  EXPECT_EQ(done[0].tasks_reassigned, 1u);
  EXPECT_EQ(done[0].duplicates_ignored, 0u);  // non-holders are refused before counting
  EXPECT_TRUE(scheduler.idle());
}

}  // namespace
}  // namespace dronerl
