// What the fault benchmarks share: a dronerl-learner child process started on a run
// directory and waited for until it listens, workers beside it, and its status.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/base/child_process.h"
#include "wire.pb.h"

namespace dronerl {

struct LearnerProcess {
  ChildProcess process;
  std::string control;  // its endpoints, from RUN_DIR/endpoints.json
  std::string status;
};

// Starts `bin`/dronerl-learner --config `config_path` --run-dir `run_dir` (--resume) with
// `sets`, its output appended to RUN_DIR/learner.out, and waits up to 30 s for its
// endpoints. Throws std::runtime_error when it exits or never listens.
LearnerProcess StartLearnerProcess(const std::string& bin, const std::string& config_path,
                                   const std::vector<std::string>& sets, const std::string& run_dir,
                                   bool resume = false);

// `bin`/dronerl-worker on `control`, output appended to `log_path`; `wrap` may put the
// command inside another (NetnsLink::Wrap runs it in another network namespace).
ChildProcess StartWorkerProcess(
    const std::string& bin, const std::string& control, int envs, const std::string& role,
    const std::string& log_path,
    const std::function<std::vector<std::string>(std::vector<std::string>)>& wrap = nullptr);

// `sets` plus what a throughput measurement needs: a run that ends only at `wall_s`, no
// checkpoints, progress lines or greedy checks during it.
std::vector<std::string> LongRunSets(const std::vector<std::string>& sets, double wall_s);

// One status query (2 s); false when the learner does not answer.
bool QueryLearnerStatus(const std::string& endpoint, wire::StatusReport* report);

}  // namespace dronerl
