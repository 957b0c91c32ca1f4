// `dronerl eval --agent policy|astar [--checkpoint FILE] --routes eval --count 1000 --local
//  [--json OUT.json] [--csv ROUTES.csv] [--threads N] [--set k=v]...`: flies the greedy policy
// or the A* agent on a route set in this process (threads over the cores) and prints the
// paper's Table 1, with SPL against the known-map shortest path. The world is the
// checkpoint's own (its saved config), unless --config names another; A* needs no checkpoint
// (without one or --config it flies the built-in defaults' world).
// With --learner tcp://HOST:PORT (the learner's control endpoint) the learner's pool flies the
// routes instead (tools/pool_eval_client.h) in the learner's world, with the checkpoint's
// weights (or, without --checkpoint, the learner's current ones); the report is the same.
// --traces K re-flies the first K routes here and writes OUT_traces.csv (tools/route_traces.h).
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "common/agents/agent_factory.h"
#include "common/agents/astar_agent.h"
#include "common/agents/eval_report.h"
#include "common/agents/known_town_grid.h"
#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"
#include "common/config/config.h"
#include "common/net/socket_security.h"
#include "common/rl/checkpoint.h"
#include "common/rl/training_state.h"
#include "common/sim/env_factory.h"
#include "tools/commands.h"
#include "tools/pool_eval_client.h"
#include "tools/progress_line.h"
#include "tools/route_traces.h"
#include "tools/town_sweep.h"

namespace dronerl {

void AddEvalCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("eval", "fly an agent on evaluation routes (Table 1)");
  struct Flags {
    std::string agent = "policy";
    std::string checkpoint, config, routes = "eval", json, csv;
    std::vector<std::string> sets;
    int count = 0;
    int threads = -1;
    bool local = false;
    std::string learner;
    double timeout_s = 600;
    int traces = 0;
    std::string towns;
    CurveClientOptions keys;
  };
  auto f = std::make_shared<Flags>();
  cmd->add_option("--agent", f->agent, "agent to fly: policy or astar")
      ->check(CLI::IsMember({"policy", "astar"}));
  cmd->add_option("--checkpoint", f->checkpoint, "checkpoint file of a training run");
  cmd->add_option("--config", f->config, "config of the world (default: the checkpoint's)");
  cmd->add_option("--set", f->sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--routes", f->routes, "route set: eval or train")
      ->check(CLI::IsMember({"eval", "train"}));
  cmd->add_option("--count", f->count, "first N routes of the set (0 = all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", f->threads, "threads (default eval.threads; 0 = one per core)");
  cmd->add_option("--json", f->json, "write the report as JSON here");
  cmd->add_option("--csv", f->csv, "write one row per route here");
  auto* local = cmd->add_flag("--local", f->local, "fly in this process");
  cmd->add_option("--learner", f->learner, "fly on this learner's pool (its control endpoint)")
      ->excludes(local);
  cmd->add_option("--timeout-s", f->timeout_s, "--learner: give up after this long")
      ->check(CLI::PositiveNumber);
  cmd->add_option(
      "--towns", f->towns,
      "fly every town of seeds A-B, each its own routes (held-out: 1000000 up), here or "
      "through --learner; "
      "the JSON gets per-town and pooled figures");
  cmd->add_option("--traces", f->traces, "write the flown path of the first K routes")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--server-public-key", f->keys.server_public_key_file,
                  "--learner: the learner's CURVE public key file (a learner with security on)");
  cmd->add_option(
      "--secret-key", f->keys.secret_key_file,
      "--learner: your CURVE secret key file; its public key must be on the allow-list");
  cmd->callback([=] {
    if (!f->local && f->learner.empty())
      throw CLI::ValidationError("eval", "choose where to fly: --local or --learner ENDPOINT");
    const bool astar = f->agent == "astar";
    if (f->checkpoint.empty() && !astar && f->learner.empty())
      throw CLI::ValidationError("--checkpoint", "the policy agent needs a checkpoint");
    proto::Checkpoint checkpoint;
    if (!f->checkpoint.empty()) {
      if (const Status s = ReadCheckpointFile(f->checkpoint, &checkpoint); !s.ok())
        throw std::runtime_error("checkpoint " + f->checkpoint + " refused: " + s.message());
    }
    Config config;
    if (!f->config.empty()) {
      config = LoadConfig(f->config, f->sets);
    } else if (!f->checkpoint.empty()) {
      config = ParseConfig(checkpoint.config_yaml(), f->checkpoint, f->sets);
    } else {
      config = ParseConfig("", "defaults", f->sets);
    }
    if (config.env.kind != "drone")
      throw std::runtime_error("eval flies drone routes; this checkpoint's env is " +
                               config.env.kind);
    // This command's, also for its pool jobs; A* has no actions to sample.
    const bool sample = config.eval.sample_actions && !astar;
    if (!astar && !f->checkpoint.empty() && !f->config.empty()) {
      // The policy must read the observation this config's sensors give.
      if (const Status s = CheckCheckpointObservation(checkpoint, config.env); !s.ok())
        throw std::runtime_error("checkpoint " + f->checkpoint + " does not fit " + f->config +
                                 ": " + s.message());
    }
    auto policy = std::make_shared<PolicySnapshot>();
    if (!astar && !f->checkpoint.empty()) {
      if (const Status s = FromProto(checkpoint.weights(), policy.get()); !s.ok())
        throw std::runtime_error("checkpoint " + f->checkpoint + ": " + s.message());
    }
    const int available =
        f->routes == "eval" ? config.env.routes.eval_routes : config.env.routes.train_routes;
    const int count = f->count == 0 ? available : f->count;
    if (count > available)
      throw CLI::ValidationError("--count", std::to_string(count) + " routes asked, the " +
                                                f->routes + " set has " +
                                                std::to_string(available));
    std::vector<int> ids(count);
    std::iota(ids.begin(), ids.end(), 0);
    const int threads = f->threads >= 0 ? f->threads : config.eval.threads;
    wire::Weights weights;
    if (!astar && !f->checkpoint.empty()) {
      weights.set_version(policy->version);
      *weights.mutable_policy() = checkpoint.weights();
    }
    if (!f->towns.empty()) {
      const std::vector<uint64_t> seeds = ParseTownRange(f->towns);
      if (!astar) PolicyAgent probe(policy);
      if (!f->learner.empty()) UseClientKeys(f->keys);
      TownSweep sweep = RunTownSweep(seeds, f->agent, f->routes, [&](uint64_t seed, Config* flown) {
        if (!f->learner.empty()) {  // one job per town on the learner's pool
          wire::EvalJob job;
          job.set_agent(f->agent);
          job.set_route_set(f->routes);
          job.set_town_seed(seed);
          job.set_sample_actions(sample);
          for (int id : ids) job.add_route_ids(id);
          if (!f->checkpoint.empty()) *job.mutable_weights() = weights;
          PoolEvalAnswer answer =
              RunPoolEvaluation(f->learner, job, static_cast<int>(f->timeout_s * 1000));
          *flown = ParseConfig(answer.config_yaml, "the learner's config");
          flown->env.town.seed = seed;
          return std::move(answer.results);
        }
        *flown = config;
        flown->env.town.seed = seed;
        const auto world = SharedWorld(flown->env);
        return FlyRoutes(world, f->routes, ids, threads, [&]() -> std::unique_ptr<RouteAgent> {
          if (astar) return std::make_unique<AStarAgent>(*world, config.eval.astar);
          return std::make_unique<PolicyAgent>(policy, sample);
        });
      });
      sweep.pooled.sample_actions = sample;
      for (EvalReport& town : sweep.towns) town.sample_actions = sample;
      std::cout << MarkdownTable({&sweep.pooled, 1});
      spdlog::info("{} towns: pooled reached {:.1f}%, worst town {:.1f}%", seeds.size(),
                   sweep.pooled.reached_pct, sweep.worst_town_reached_pct);
      const std::string json = TownSweepToJson(sweep);
      if (!f->json.empty()) {
        WriteFileAtomically(f->json, json);
      } else {
        std::cout << json;
      }
      *exit_code = 0;
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    std::vector<RouteResult> results;
    if (f->keys.enabled() && f->learner.empty())
      throw CLI::ValidationError("eval", "--server-public-key/--secret-key go with --learner");
    if (!f->learner.empty()) {
      UseClientKeys(f->keys);
      wire::EvalJob job;
      job.set_agent(f->agent);
      job.set_route_set(f->routes);
      job.set_sample_actions(sample);
      for (int id : ids) job.add_route_ids(id);
      if (!f->checkpoint.empty()) *job.mutable_weights() = weights;
      ProgressLine progress("eval " + f->agent + " (pool)", "routes", count);
      PoolEvalAnswer answer =
          RunPoolEvaluation(f->learner, job, static_cast<int>(f->timeout_s * 1000),
                            [&](uint32_t done, uint32_t) { progress.Update(done); });
      progress.Update(count);
      progress.Finish();
      results = std::move(answer.results);
      config = ParseConfig(answer.config_yaml, "the learner's config");  // the world flown
      spdlog::info("pool: {} workers, {} tasks reassigned, {} duplicate results ignored",
                   answer.workers_used, answer.tasks_reassigned, answer.duplicates_ignored);
    }
    const auto world = SharedWorld(config.env);
    if (f->learner.empty()) {
      // Refuses a policy that does not fit the drone, before threads.
      if (!astar) PolicyAgent probe(policy);
      ProgressLine progress("eval " + f->agent, "routes", count);
      results = FlyRoutes(
          world, f->routes, ids, threads,
          [&]() -> std::unique_ptr<RouteAgent> {
            if (astar) return std::make_unique<AStarAgent>(*world, config.eval.astar);
            return std::make_unique<PolicyAgent>(policy, sample);
          },
          [&](size_t done) { progress.Update(static_cast<long long>(done)); });
      progress.Finish();
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    AddReferenceLengths(world, config.eval.astar, f->routes, results);
    EvalReport report = Aggregate(f->agent, f->routes, results, wall);
    report.sample_actions = sample;
    std::cout << MarkdownTable({&report, 1});
    const std::string json = ReportToJson(report);
    if (!f->json.empty()) {
      WriteFileAtomically(f->json, json);
    } else {
      std::cout << json;
    }
    if (!f->csv.empty()) WriteRouteCsv(f->csv, results);
    if (f->traces > 0 && !astar && f->checkpoint.empty()) {
      spdlog::warn("--traces needs --checkpoint for the policy agent: no traces written");
    } else if (f->traces > 0) {
      const std::filesystem::path traces = TracesPathFor(f->json.empty() ? "eval" : f->json);
      const std::span<const int> traced(ids.data(), std::min<size_t>(f->traces, ids.size()));
      const auto flown = WriteRouteTraces(
          traces, world, f->routes, traced,
          MakeAgentFactory(f->agent, *world, config.eval.astar, astar ? nullptr : policy, sample));
      for (size_t i = 0; i < flown.size(); ++i)
        if (flown[i].outcome != results[i].outcome || flown[i].steps != results[i].steps)
          spdlog::warn("trace of route {} differs from its evaluated flight", flown[i].route);
      spdlog::info("traces of {} routes in {}", flown.size(), traces.string());
    }
    if (astar) {
      spdlog::info("{} routes in {:.1f} s, A* agent", count, wall);
    } else {
      spdlog::info("{} routes in {:.1f} s, policy version {}", count, wall, policy->version);
    }
    *exit_code = 0;
  });
}

}  // namespace dronerl
