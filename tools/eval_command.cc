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
#include <optional>
#include <string>
#include <vector>

#include "common/agents/agent_factory.h"
#include "common/agents/eval_report.h"
#include "common/agents/known_town_grid.h"
#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"
#include "common/app/config.h"
#include "common/base/json.h"
#include "common/net/socket_security.h"
#include "common/rl/checkpoint.h"
#include "common/rl/training_state.h"
#include "common/sim/env_factory.h"
#include "common/sim/swarm_routes.h"
#include "tools/commands.h"
#include "tools/flight_setup.h"
#include "tools/pool_eval_client.h"
#include "tools/progress_line.h"
#include "tools/route_traces.h"
#include "tools/town_sweep.h"

namespace dronerl {
namespace {

struct EvalFlags : FlightFlags {
  std::string json, csv;
  int count = 0;
  int threads = -1;
  bool local = false;
  std::string learner;
  double timeout_s = 600;
  int traces = 0;
  std::string towns;
  CurveClientOptions keys;
};

// What the flags ask for, checked and resolved once: the world's config, the policy, the
// routes and how they are flown.
struct EvalRequest {
  bool astar = false;
  bool sample = false;  // this command's, also for its pool jobs; A* has no actions to sample
  proto::Checkpoint checkpoint;
  Config config;
  std::shared_ptr<PolicySnapshot> policy = std::make_shared<PolicySnapshot>();
  wire::Weights weights;  // the checkpoint's, for the pool; empty without --checkpoint
  std::vector<int> ids;   // the first --count routes of the set
  int threads = 0;
};

// The checkpoint, the world's config (--config, else the checkpoint's, else the defaults)
// and the route ids; throws CLI::ValidationError or std::runtime_error on a bad request.
EvalRequest ParseEvalRequest(const EvalFlags& f) {
  if (!f.local && f.learner.empty())
    throw CLI::ValidationError("eval", "choose where to fly: --local or --learner ENDPOINT");
  EvalRequest r;
  r.astar = f.agent == "astar";
  if (f.checkpoint.empty() && !r.astar && f.learner.empty())
    throw CLI::ValidationError("--checkpoint", "the policy agent needs a checkpoint");
  FlightSetup setup = LoadFlightSetup("eval", f, !r.astar);
  r.checkpoint = std::move(setup.checkpoint);
  r.config = std::move(setup.config);
  r.policy = std::move(setup.policy);
  r.sample = r.config.eval.sample_actions && !r.astar;
  const int available =
      f.routes == "eval" ? r.config.env.routes.eval_routes : r.config.env.routes.train_routes;
  const int count = f.count == 0 ? available : f.count;
  if (count > available)
    throw CLI::ValidationError("--count", std::to_string(count) + " routes asked, the " + f.routes +
                                              " set has " + std::to_string(available));
  r.ids.resize(count);
  std::iota(r.ids.begin(), r.ids.end(), 0);
  r.threads = f.threads >= 0 ? f.threads : r.config.eval.threads;
  if (!r.astar && !f.checkpoint.empty()) {
    r.weights.set_version(r.policy->version);
    *r.weights.mutable_policy() = r.checkpoint.weights();
  }
  return r;
}

// The agents of this request on `world`: A*, or the policy (refused here, before any thread
// flies, if it does not fit the drone).
AgentFactory AgentsFor(const EvalFlags& f, const EvalRequest& r, const World& world) {
  return MakeAgentFactory(f.agent, world, r.config.eval.astar, r.astar ? nullptr : r.policy,
                          r.sample);
}

// The pool job of this request (town_seed, when given, picks the learner's world's town).
wire::EvalJob PoolJob(const EvalFlags& f, const EvalRequest& r,
                      std::optional<uint64_t> town_seed = std::nullopt) {
  wire::EvalJob job;
  job.set_agent(f.agent);
  job.set_route_set(f.routes);
  if (town_seed) job.set_town_seed(*town_seed);
  job.set_sample_actions(r.sample);
  for (int id : r.ids) job.add_route_ids(id);
  if (!f.checkpoint.empty()) *job.mutable_weights() = r.weights;
  return job;
}

// The report as JSON, into --json, else on stdout. A flown checkpoint's counters go with it
// ("checkpoint": env steps, iterations, policy version), so that a report tells which point
// of which run it measured (tools/checkpoint_curve.py reads them).
void WriteJson(const EvalFlags& f, const EvalRequest& r, Json json) {
  if (!f.checkpoint.empty()) {
    const auto& counters = r.checkpoint.counters();
    json["checkpoint"] = Json{{"path", f.checkpoint},
                              {"env_steps", counters.env_steps()},
                              {"iterations", counters.iterations()},
                              {"policy_version", r.checkpoint.weights().version()}};
  }
  const std::string text = JsonIndented(json);
  if (!f.json.empty()) {
    WriteFileAtomically(f.json, text);
  } else {
    std::cout << text;
  }
}

// --towns: every town of the range flown with its own routes, here or one pool job per town;
// prints the pooled table and writes per-town and pooled figures.
void EvalTowns(const EvalFlags& f, const EvalRequest& r) {
  const std::vector<uint64_t> seeds = ParseTownRange(f.towns);
  if (!r.astar) PolicyAgent probe(r.policy);
  if (!f.learner.empty()) UseClientKeys(f.keys);
  TownSweep sweep = RunTownSweep(seeds, f.agent, f.routes, [&](uint64_t seed, Config* flown) {
    if (!f.learner.empty()) {
      PoolEvalAnswer answer =
          RunPoolEvaluation(f.learner, PoolJob(f, r, seed), static_cast<int>(f.timeout_s * 1000));
      *flown = ParseConfig(answer.config_yaml, "the learner's config");
      flown->env.town.seed = seed;
      return std::move(answer.results);
    }
    *flown = r.config;
    flown->env.town.seed = seed;
    const auto world = SharedWorld(flown->env);
    return FlyRoutes(world, f.routes, r.ids, r.threads, AgentsFor(f, r, *world));
  });
  sweep.pooled.sample_actions = r.sample;
  for (EvalReport& town : sweep.towns) town.sample_actions = r.sample;
  std::cout << MarkdownTable({&sweep.pooled, 1});
  spdlog::info("{} towns: pooled reached {:.1f}%, worst town {:.1f}%", seeds.size(),
               sweep.pooled.reached_pct, sweep.worst_town_reached_pct);
  WriteJson(f, r, TownSweepJson(sweep));
}

// The routes flown on the learner's pool; r.config becomes the learner's (the world flown).
std::vector<RouteResult> EvalOnPool(const EvalFlags& f, EvalRequest& r) {
  UseClientKeys(f.keys);
  const int count = static_cast<int>(r.ids.size());
  ProgressLine progress("eval " + f.agent + " (pool)", "routes", count);
  PoolEvalAnswer answer =
      RunPoolEvaluation(f.learner, PoolJob(f, r), static_cast<int>(f.timeout_s * 1000),
                        [&](uint32_t done, uint32_t) { progress.Update(done); });
  progress.Update(count);
  progress.Finish();
  r.config = ParseConfig(answer.config_yaml, "the learner's config");
  spdlog::info("pool: {} workers, {} tasks reassigned, {} duplicate results ignored",
               answer.workers_used, answer.tasks_reassigned, answer.duplicates_ignored);
  return std::move(answer.results);
}

// The routes flown in this process, on r.threads threads.
std::vector<RouteResult> EvalLocally(const EvalFlags& f, const EvalRequest& r,
                                     const std::shared_ptr<const World>& world) {
  const AgentFactory agents = AgentsFor(f, r, *world);
  ProgressLine progress("eval " + f.agent, "routes", static_cast<long long>(r.ids.size()));
  std::vector<RouteResult> results =
      FlyRoutes(world, f.routes, r.ids, r.threads, agents,
                [&](size_t done) { progress.Update(static_cast<long long>(done)); });
  progress.Finish();
  return results;
}

// --traces K: the first K routes re-flown here with their paths, checked against `results`.
void WriteTraces(const EvalFlags& f, const EvalRequest& r,
                 const std::shared_ptr<const World>& world,
                 const std::vector<RouteResult>& results) {
  if (f.traces <= 0) return;
  if (!r.astar && f.checkpoint.empty()) {
    spdlog::warn("--traces needs --checkpoint for the policy agent: no traces written");
    return;
  }
  const std::filesystem::path traces = TracesPathFor(f.json.empty() ? "eval" : f.json);
  // A swarm's traces are of whole swarms, so that each is the report's own flight: the last
  // traced route's swarm (SwarmGroupOf, as the report flew it) is traced to its end.
  const int drones = world->options().swarm.drones;
  size_t k = std::min<size_t>(f.traces, r.ids.size());
  while (k > 0 && k < r.ids.size() &&
         SwarmGroupOf(r.ids[k], drones) == SwarmGroupOf(r.ids[k - 1], drones))
    ++k;
  if (k > static_cast<size_t>(f.traces))
    spdlog::info("--traces {}: {} routes traced, whole swarms of {}", f.traces, k, drones);
  const std::span<const int> traced(r.ids.data(), k);
  const auto flown = WriteRouteTraces(traces, world, f.routes, traced, AgentsFor(f, r, *world));
  for (size_t i = 0; i < flown.size(); ++i)
    if (flown[i].outcome != results[i].outcome || flown[i].steps != results[i].steps)
      spdlog::warn("trace of route {} differs from its evaluated flight", flown[i].route);
  spdlog::info("traces of {} routes in {}", flown.size(), traces.string());
}

// The whole command: one town here or on the pool (Table 1, JSON, CSV, traces), or --towns.
void RunEval(const EvalFlags& f) {
  EvalRequest r = ParseEvalRequest(f);
  if (!f.towns.empty()) {
    EvalTowns(f, r);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  if (f.keys.enabled() && f.learner.empty())
    throw CLI::ValidationError("eval", "--server-public-key/--secret-key go with --learner");
  std::vector<RouteResult> results;
  if (!f.learner.empty()) results = EvalOnPool(f, r);
  const auto world = SharedWorld(r.config.env);
  if (f.learner.empty()) results = EvalLocally(f, r, world);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  AddReferenceLengths(world, r.config.eval.astar, f.routes, results);
  EvalReport report = Aggregate(f.agent, f.routes, results, wall);
  report.sample_actions = r.sample;
  std::cout << MarkdownTable({&report, 1});
  WriteJson(f, r, ReportJson(report));
  if (!f.csv.empty()) WriteRouteCsv(f.csv, results);
  WriteTraces(f, r, world, results);
  if (r.astar) {
    spdlog::info("{} routes in {:.1f} s, A* agent", r.ids.size(), wall);
  } else {
    spdlog::info("{} routes in {:.1f} s, policy version {}", r.ids.size(), wall, r.policy->version);
  }
}

}  // namespace

void AddEvalCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("eval", "fly an agent on evaluation routes (Table 1)");
  auto f = std::make_shared<EvalFlags>();
  AddFlightFlags(cmd, f.get(), "agent to fly: policy or astar");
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
    RunEval(*f);
    *exit_code = 0;
  });
}

}  // namespace dronerl
