// A worker's evaluation tasks: Task (agent, route set, route ids, weights) -> FlyRoutes with
// the named agent (greedy policy with the task's weights, or A*) -> one wire RouteResult per
// route in a TaskResult. TaskRunner runs one task at a time on its own thread, so the worker's
// loop keeps heartbeating while a long A* task flies; a `background` task (the learner's
// periodic check while the worker trains) flies at idle CPU priority beside the collector.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/app/config.h"
#include "common/sim/world.h"
#include "wire.pb.h"

namespace dronerl {

// Flies the task's routes on `threads` threads with the task's agent (MakeAgentFactory over
// the task's weights, or A* with config.eval.astar). Never throws: a task that cannot run
// comes back with `error` set and no results.
wire::TaskResult RunTask(const wire::Task& task, const std::shared_ptr<const World>& world,
                         const Config& config, int threads);

class TaskRunner {
 public:
  // `config` is the learner's (from the welcome); its world is the process's SharedWorld.
  TaskRunner(Config config, int threads);
  ~TaskRunner();  // waits for the running task

  bool busy() const { return busy_.load(); }
  // Starts `task` on the runner's thread; false when a task still runs (the learner hands out
  // one task per worker, so this only happens after a confused learner).
  bool Start(const wire::Task& task);
  // The finished task's result, once.
  std::optional<wire::TaskResult> TakeResult();

 private:
  Config config_;
  int threads_;
  std::thread thread_;
  std::atomic<bool> busy_{false};
  std::mutex mutex_;
  std::optional<wire::TaskResult> result_;  // guarded by mutex_
};

}  // namespace dronerl
