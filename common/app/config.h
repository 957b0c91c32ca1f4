// The whole configuration of a run: one struct of sections, read from YAML (configs/*.yaml),
// overridden by `--set section.key=value`, validated once at start-up and saved beside the
// run's outputs. Every section is owned by the library that uses it and lists its fields in
// Visit() (common/config/config_fields.h); only the programs (learner, worker, tools, bench,
// python) see them all, here, and hand each library its own section.
#pragma once

#include <string>
#include <vector>

#include "common/agents/eval_options.h"
#include "common/config/config_fields.h"
#include "common/net/cluster_options.h"
#include "common/net/security_options.h"
#include "common/nn/network_options.h"
#include "common/rl/a2c_options.h"
#include "common/rl/train_options.h"
#include "common/sim/env_options.h"

namespace dronerl {

struct Config {
  EnvOptions env;            // which environment and, for the drone, its world
  NetworkOptions network;    // actor and critic architecture
  A2COptions a2c;            // the algorithm's hyperparameters (Stable-Baselines3 names)
  TrainOptions train;        // how long, how many envs, checkpoints and logging
  EvalOptions eval;          // evaluation and the A* agent
  ClusterOptions cluster;    // learner sockets, barrier, heartbeats
  SecurityOptions security;  // CURVE keys and the allow-list of worker keys

  template <class V>
  void Visit(V& v) {
    v.Section("env", env);
    v.Section("network", network);
    v.Section("a2c", a2c);
    v.Section("train", train);
    v.Section("eval", eval);
    v.Section("cluster", cluster);
    v.Section("security", security);
  }
};

// Reads `path`, applies `overrides` ("a.b.c=value", in order) and validates everything.
// Throws ConfigError with one line naming the file (or "--set"), the key, the value and the
// problem. A missing key keeps its default.
Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from YAML text (a checkpoint's saved config); `source` names it in errors.
Config ParseConfig(const std::string& yaml_text, const std::string& source,
                   const std::vector<std::string>& overrides = {});

// The resolved config as YAML, every field present; ParseConfig(ConfigToYaml(c)) == c.
std::string ConfigToYaml(const Config& config);

}  // namespace dronerl
