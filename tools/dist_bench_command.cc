// `dronerl bench scaling|cluster|learner-capacity|silent-peer|outside-peers|chaos`: the distributed
// system's benchmarks (bench/), as children of `dronerl bench`. Each prints one JSON object.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/chaos_bench.h"
#include "bench/cluster_bench.h"
#include "bench/learner_capacity_bench.h"
#include "bench/outside_peers_bench.h"
#include "bench/scaling_bench.h"
#include "bench/silent_peer_bench.h"
#include "tools/commands.h"

namespace dronerl {

void AddDistBenchCommands(CLI::App& bench, int* exit_code) {
  {
    auto* cmd = bench.add_subcommand(
        "scaling", "serial mode vs a learner + W worker processes over TCP loopback");
    auto o = std::make_shared<ScalingBenchOptions>();
    auto json = std::make_shared<bool>(false);
    o->config_path = "configs/default.yaml";
    cmd->add_option("--config", o->config_path, "YAML config file");
    cmd->add_option("--set", o->sets, "override a field: section.key=value (repeatable)");
    cmd->add_option("--seconds", o->seconds, "measured seconds per mode and round")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--rounds", o->rounds, "alternations of serial and distributed")
        ->check(CLI::Range(1, 20));
    cmd->add_option("--workers", o->workers, "worker processes")->check(CLI::Range(1, 64));
    cmd->add_flag("--json", *json, "print JSON (the only format)");
    cmd->callback([=] {
      std::cout << ToJson(RunScalingBench(*o)) << std::endl;
      *exit_code = 0;
    });
  }
  {
    auto* cmd = bench.add_subcommand(
        "cluster",
        "a learner and W workers on emulated hosts (network namespaces, tbf-shaped links)");
    auto o = std::make_shared<ClusterBenchOptions>();
    auto relay = std::make_shared<std::string>("on");
    auto json = std::make_shared<bool>(false);
    cmd->add_option("--config", o->config_path, "YAML config file");
    cmd->add_option("--set", o->sets, "override a field: section.key=value (repeatable)");
    cmd->add_option("--hosts", o->hosts, "emulated worker hosts")->check(CLI::Range(1, 64));
    cmd->add_option("--workers-per-host", o->workers_per_host,
                    "workers on each host, one point each, e.g. 1,2,4,8")
        ->delimiter(',')
        ->check(CLI::Range(1, 64));
    cmd->add_option("--link-mbit", o->link_mbit, "every link's rate, both directions")
        ->check(CLI::Range(1.0, 100000.0));
    cmd->add_option("--relay", *relay,
                    "on: a dronerl-relay per host; off: every worker "
                    "subscribes to the learner")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--straggler-factor", o->straggler_factor,
                    "one worker waits this many times env.sim_latency_ms (1: none)")
        ->check(CLI::Range(1.0, 100.0));
    cmd->add_option("--seconds", o->seconds, "measured seconds per point")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--warmup-s", o->warmup_s, "trained seconds before each measurement")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--json", *json, "print JSON (the only format)");
    cmd->callback([=] {
      o->relay = *relay == "on";
      const ClusterBenchResult result = RunClusterBench(*o);
      std::cout << ToJson(result) << std::endl;
      if (!result.skipped.empty()) std::cerr << "SKIP: " << result.skipped << std::endl;
      *exit_code = result.skipped.empty() ? 0 : 77;  // 77: cannot run here (ctest's skip)
    });
  }
  {
    auto* cmd = bench.add_subcommand(
        "learner-capacity",
        "one learner process fed replayed rollouts at full speed; profile; bytes on the wire");
    auto o = std::make_shared<CapacityBenchOptions>();
    auto json = std::make_shared<bool>(false);
    o->config_path = "configs/default.yaml";
    cmd->add_option("--config", o->config_path, "YAML config file");
    cmd->add_option("--set", o->sets, "override a field: section.key=value (repeatable)");
    cmd->add_option("--seconds", o->seconds, "measured seconds")->check(CLI::PositiveNumber);
    cmd->add_option("--peers", o->peers, "replaying peers (virtual workers)")
        ->check(CLI::Range(1, 256));
    cmd->add_option("--envs", o->envs_per_peer,
                    "envs per replayed rollout (default: 64 for every 4 learner threads)")
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--threads", o->threads,
                    "learner thread counts, run one after the other, e.g. 1,2 or 1,16 "
                    "(default: cluster.learner_threads)")
        ->delimiter(',')
        ->check(CLI::Range(1, 256));
    cmd->add_flag("--json", *json, "print JSON (the only format)");
    cmd->callback([=] {
      std::cout << ToJson(RunCapacityBench(*o)) << std::endl;
      *exit_code = 0;
    });
  }
  {
    auto* cmd = bench.add_subcommand(
        "silent-peer",
        "a learner + one worker, without and then beside a peer that never delivers");
    auto o = std::make_shared<SilentPeerBenchOptions>();
    auto json = std::make_shared<bool>(false);
    o->config_path = "configs/default.yaml";
    cmd->add_option("--config", o->config_path, "YAML config file");
    cmd->add_option("--set", o->sets, "override a field: section.key=value (repeatable)");
    cmd->add_option("--seconds", o->seconds, "measured seconds per phase")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--envs", o->envs, "the real worker's envs (default train.num_envs)")
        ->check(CLI::Range(0, 4096));
    cmd->add_flag("--json", *json, "print JSON (the only format)");
    cmd->callback([=] {
      std::cout << ToJson(RunSilentPeerBench(*o)) << std::endl;
      *exit_code = 0;
    });
  }
  {
    auto* cmd = bench.add_subcommand(
        "outside-peers",
        "a learner + one worker, without and beside one of issue 25's outside probes");
    auto o = std::make_shared<OutsidePeersBenchOptions>();
    auto json = std::make_shared<bool>(false);
    o->config_path = "configs/default.yaml";
    cmd->add_option("--config", o->config_path, "YAML config file");
    cmd->add_option("--set", o->sets, "override a field: section.key=value (repeatable)");
    cmd->add_option("--probe", o->probe, "eval-flood, task-hoarder, rehello or rehello-reconnect");
    cmd->add_option("--seconds", o->seconds, "measured seconds after the peer joins")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--window", o->window_s, "seconds per measured window")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--envs", o->envs, "the real worker's envs (default train.num_envs)")
        ->check(CLI::Range(0, 4096));
    cmd->add_flag("--json", *json, "print JSON (the only format)");
    cmd->callback([=] {
      std::cout << ToJson(RunOutsidePeersBench(*o)) << std::endl;
      *exit_code = 0;
    });
  }
  {
    auto* cmd = bench.add_subcommand(
        "chaos", "a learner, 3 training and 1 eval worker under random faults, then recovery");
    auto o = std::make_shared<ChaosBenchOptions>();
    auto json = std::make_shared<bool>(false);
    o->config_path = "configs/default.yaml";
    cmd->add_option("--config", o->config_path, "YAML config file");
    cmd->add_option("--set", o->sets, "override a field: section.key=value (repeatable)");
    cmd->add_option("--minutes", o->minutes, "minutes of faults")->check(CLI::PositiveNumber);
    cmd->add_option("--recovery-s", o->recovery_s, "fault-free seconds measured at the end")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--warmup-s", o->warmup_s, "fault-free seconds measured before the faults")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--envs", o->envs, "envs per training worker")->check(CLI::Range(1, 4096));
    cmd->add_option("--seed", o->seed, "seed of the fault schedule");
    cmd->add_option("--faults", o->faults,
                    "fault kinds to inject, comma-separated (default all): worker_kill9, "
                    "worker_sigstop, garbage_peer, oversized_peer, silent_peer, rejected_peer, "
                    "learner_kill9_resume, cut_link")
        ->delimiter(',');
    auto no_cut = std::make_shared<bool>(false);
    cmd->add_flag("--no-cut-links", *no_cut,
                  "inject no cut links (they need root and network namespaces)");
    cmd->add_flag("--json", *json, "print JSON (the only format)");
    cmd->callback([=] {
      o->cut_links = !*no_cut;
      std::cout << ToJson(RunChaosBench(*o)) << std::endl;
      *exit_code = 0;
    });
  }
}

}  // namespace dronerl
