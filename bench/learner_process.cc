// StartLearnerProcess: fork+exec, then poll endpoints.json until the learner listens.
#include "bench/learner_process.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "common/app/status_client.h"

namespace dronerl {

LearnerProcess StartLearnerProcess(const std::string& bin, const std::string& config_path,
                                   const std::vector<std::string>& sets, const std::string& run_dir,
                                   bool resume) {
  std::filesystem::create_directories(run_dir);
  std::error_code ignored;
  std::filesystem::remove(std::filesystem::path(run_dir) / "endpoints.json", ignored);
  std::vector<std::string> args = {bin + "/dronerl-learner", "--config", config_path, "--run-dir",
                                   run_dir};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  if (resume) args.push_back("--resume");
  LearnerProcess learner;
  learner.process = ChildProcess(args, run_dir + "/learner.out");
  std::string error;
  for (int i = 0; i < 1500 && learner.control.empty(); ++i) {
    if (!learner.process.running())
      throw std::runtime_error("the learner exited at start (see " + run_dir + "/learner.out)");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    learner.control = EndpointFromRunDir(run_dir, "control", &error);
    learner.status = EndpointFromRunDir(run_dir, "status", &error);
  }
  if (learner.control.empty() || learner.status.empty())
    throw std::runtime_error("the learner did not listen: " + error);
  return learner;
}

ChildProcess StartWorkerProcess(
    const std::string& bin, const std::string& control, int envs, const std::string& role,
    const std::string& log_path,
    const std::function<std::vector<std::string>(std::vector<std::string>)>& wrap) {
  std::vector<std::string> argv = {bin + "/dronerl-worker", "--learner", control, "--envs",
                                   std::to_string(envs),    "--role",    role};
  return ChildProcess(wrap ? wrap(std::move(argv)) : argv, log_path);
}

std::vector<std::string> LongRunSets(const std::vector<std::string>& sets, double wall_s) {
  std::vector<std::string> all = sets;
  all.insert(all.end(),
             {"train.total_env_steps=100000000000", "train.max_wall_s=" + std::to_string(wall_s),
              "train.checkpoint_every_iters=100000000", "train.log_every_s=1000",
              // Training throughput only: serial mode would fly its greedy checks inline and
              // the learner on a background thread, which are different work.
              "eval.every_iters=0"});
  return all;
}

bool QueryLearnerStatus(const std::string& endpoint, wire::StatusReport* report) {
  const StatusAnswer answer = QueryStatus(endpoint, 2000, 2);
  std::string error;
  return answer.ok && ParseStatusJson(answer.json, report, &error);
}

}  // namespace dronerl
