// EvalScheduler: a FIFO of tasks over all jobs, one task in flight per worker, results filed
// by route position so that each route is counted once whoever flew it.
#include "learner/eval_scheduler.h"

#include <algorithm>

#include "common/net/eval_wire.h"

namespace dronerl {

uint64_t EvalScheduler::Submit(EvalJobSpec spec, double now_s) {
  const uint64_t id = next_job_id_++;
  Job& job = jobs_[id];
  job.out.job_id = id;
  job.out.started_s = now_s;
  const size_t n = spec.route_ids.size();
  job.results.resize(n);
  job.missing = n;
  const size_t per = static_cast<size_t>(std::max(1, routes_per_task_));
  for (size_t begin = 0; begin < n; begin += per) {
    std::vector<size_t> positions;
    for (size_t p = begin; p < std::min(n, begin + per); ++p) positions.push_back(p);
    queue_.push_back({id, static_cast<uint32_t>(job.tasks.size())});
    job.tasks.push_back(std::move(positions));
  }
  job.out.spec = std::move(spec);
  if (n == 0) Finish(id);
  return id;
}

std::vector<std::pair<uint32_t, wire::Task>> EvalScheduler::Assign(
    const std::vector<uint32_t>& eligible) {
  std::vector<std::pair<uint32_t, wire::Task>> out;
  for (uint32_t worker : eligible) {
    if (busy(worker)) continue;
    // Skip tasks whose every route got a result meanwhile (a lost worker's answer came late).
    while (!queue_.empty()) {
      const TaskRef ref = queue_.front();
      auto job = jobs_.find(ref.job_id);
      if (job == jobs_.end()) {
        queue_.pop_front();
        continue;
      }
      const auto& positions = job->second.tasks[ref.task_id];
      const bool open = std::any_of(positions.begin(), positions.end(),
                                    [&](size_t p) { return !job->second.results[p]; });
      if (!open) {
        queue_.pop_front();
        continue;
      }
      break;
    }
    if (queue_.empty()) break;
    const TaskRef ref = queue_.front();
    queue_.pop_front();
    Job& job = jobs_.at(ref.job_id);
    wire::Task task;
    task.set_job_id(ref.job_id);
    task.set_task_id(ref.task_id);
    task.set_agent(job.out.spec.agent);
    task.set_route_set(job.out.spec.route_set);
    for (size_t p : job.tasks[ref.task_id]) task.add_route_ids(job.out.spec.route_ids[p]);
    if (job.out.spec.agent == "policy") {
      *task.mutable_weights() = job.out.spec.weights;
      task.set_weights_version(job.out.spec.weights.version());
    }
    in_flight_[worker] = ref;
    job.out.workers_used.insert(worker);
    out.emplace_back(worker, std::move(task));
  }
  return out;
}

Status EvalScheduler::OnResult(uint32_t worker_id, const wire::TaskResult& result) {
  auto flight = in_flight_.find(worker_id);
  if (flight != in_flight_.end() && flight->second.job_id == result.job_id() &&
      flight->second.task_id == result.task_id())
    in_flight_.erase(flight);
  auto it = jobs_.find(result.job_id());
  if (it == jobs_.end()) return Status::Ok();
  Job& job = it->second;
  if (result.task_id() >= job.tasks.size())
    return Status::InvalidArgument("task result for task " + std::to_string(result.task_id()) +
                                   " of job " + std::to_string(result.job_id()) + ", which has " +
                                   std::to_string(job.tasks.size()));
  if (!result.error().empty()) {
    job.out.error = "task " + std::to_string(result.task_id()) + " failed on worker " +
                    std::to_string(worker_id) + ": " + result.error();
    Finish(result.job_id());
    return Status::Ok();
  }
  const auto& positions = job.tasks[result.task_id()];
  if (result.results_size() != static_cast<int>(positions.size()))
    return Status::InvalidArgument("task result with " + std::to_string(result.results_size()) +
                                   " routes, the task has " + std::to_string(positions.size()));
  for (int i = 0; i < result.results_size(); ++i) {
    const auto& r = result.results(i);
    if (r.route_id() != job.out.spec.route_ids[positions[i]])
      return Status::InvalidArgument("task result for route " + std::to_string(r.route_id()) +
                                     ", the task's route " + std::to_string(i) + " is " +
                                     std::to_string(job.out.spec.route_ids[positions[i]]));
    if (const Status s = CheckWireRouteResult(r); !s.ok()) return s.WithContext("task result");
  }
  for (int i = 0; i < result.results_size(); ++i) {
    auto& slot = job.results[positions[i]];
    if (slot) {
      ++job.out.duplicates_ignored;
      continue;
    }
    slot = result.results(i);
    --job.missing;
    progressed_.insert(result.job_id());
  }
  if (job.missing == 0) Finish(result.job_id());
  return Status::Ok();
}

void EvalScheduler::OnWorkerLost(uint32_t worker_id) {
  auto flight = in_flight_.find(worker_id);
  if (flight == in_flight_.end()) return;
  auto job = jobs_.find(flight->second.job_id);
  if (job != jobs_.end()) {
    ++job->second.out.tasks_reassigned;
    queue_.push_front(flight->second);
  }
  in_flight_.erase(flight);
}

void EvalScheduler::Finish(uint64_t job_id) {
  auto it = jobs_.find(job_id);
  Job& job = it->second;
  if (job.out.error.empty())
    for (auto& r : job.results) job.out.results.push_back(std::move(*r));
  // Workers still flying this job's tasks stay busy until they answer (or are lost).
  finished_.push_back(std::move(job.out));
  jobs_.erase(it);
}

std::vector<EvalScheduler::Progress> EvalScheduler::TakeProgress() {
  std::vector<Progress> out;
  for (uint64_t id : progressed_) {
    auto it = jobs_.find(id);
    if (it == jobs_.end()) continue;  // finished: its result says the rest
    const Job& job = it->second;
    const auto total = static_cast<uint32_t>(job.results.size());
    out.push_back({id, job.out.spec.client, total - static_cast<uint32_t>(job.missing), total});
  }
  progressed_.clear();
  return out;
}

std::vector<FinishedEvalJob> EvalScheduler::TakeFinished() {
  std::vector<FinishedEvalJob> out;
  out.swap(finished_);
  return out;
}

}  // namespace dronerl
