// EvalScheduler: a FIFO of tasks over all jobs, one task in flight per worker with a
// deadline, results filed by route position so that each route is counted once whoever flew
// it, and a bounded number of tries per task so that every job ends.
#include "learner/eval_scheduler.h"

#include <algorithm>
#include <cstdio>

#include "common/sim/swarm_routes.h"
#include "common/wire/eval_wire.h"

namespace dronerl {

uint64_t EvalScheduler::Submit(EvalJobSpec spec, double now_s, bool ahead) {
  const uint64_t id = next_job_id_++;
  Job& job = jobs_[id];
  job.out.job_id = id;
  job.out.started_s = now_s;
  const size_t n = spec.route_ids.size();
  job.results.resize(n);
  job.missing = n;
  const size_t per = static_cast<size_t>(std::max(1, routes_per_task_));
  std::vector<TaskRef> refs;
  const auto& ids = spec.route_ids;
  for (size_t begin = 0, end = 0; begin < n; begin = end) {
    end = std::min(n, begin + per);
    while (swarm_drones_ > 1 && end < n &&
           SwarmGroupOf(ids[end], swarm_drones_) == SwarmGroupOf(ids[end - 1], swarm_drones_))
      ++end;  // the rest of the last route's swarm
    std::vector<size_t> positions;
    for (size_t p = begin; p < end; ++p) positions.push_back(p);
    refs.push_back({id, static_cast<uint32_t>(job.tasks.size())});
    job.tasks.push_back(std::move(positions));
  }
  queue_.insert(ahead ? queue_.begin() : queue_.end(), refs.begin(), refs.end());
  job.attempts.assign(job.tasks.size(), 0);
  job.tried_by.resize(job.tasks.size());
  job.out.spec = std::move(spec);
  if (n == 0) Finish(id);
  return id;
}

bool EvalScheduler::TaskOpen(const Job& job, uint32_t task_id) const {
  const auto& positions = job.tasks[task_id];
  return std::any_of(positions.begin(), positions.end(), [&](size_t p) { return !job.results[p]; });
}

std::string EvalScheduler::RoutesOf(const Job& job, uint32_t task_id) const {
  const auto& positions = job.tasks[task_id];
  std::vector<int> ids;
  for (size_t p : positions) ids.push_back(job.out.spec.route_ids[p]);
  std::string text = job.out.spec.route_set + " routes ";
  bool contiguous = !ids.empty();
  for (size_t i = 1; i < ids.size(); ++i) contiguous &= ids[i] == ids[i - 1] + 1;
  if (contiguous && ids.size() > 1)
    return text + std::to_string(ids.front()) + "-" + std::to_string(ids.back());
  for (size_t i = 0; i < ids.size(); ++i) text += (i ? "," : "") + std::to_string(ids[i]);
  return text;
}

std::vector<std::pair<uint32_t, wire::Task>> EvalScheduler::Assign(
    const std::vector<uint32_t>& eligible, double now_s) {
  std::vector<std::pair<uint32_t, wire::Task>> out;
  // Drop from the front what needs no flight any more (finished jobs; tasks whose every route
  // got a result meanwhile, e.g. a lost worker's answer came late).
  auto prune = [&] {
    for (auto it = queue_.begin(); it != queue_.end();) {
      auto job = jobs_.find(it->job_id);
      if (job == jobs_.end() || !TaskOpen(job->second, it->task_id))
        it = queue_.erase(it);
      else
        ++it;
    }
  };
  prune();
  for (uint32_t worker : eligible) {
    if (queue_.empty()) break;
    if (busy(worker) || overdue_.count(worker)) continue;
    // The first task this worker has not tried, unless every eligible worker has (then any).
    auto pick = queue_.end();
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      const auto& tried = jobs_.at(it->job_id).tried_by[it->task_id];
      const bool all_tried = std::all_of(eligible.begin(), eligible.end(),
                                         [&](uint32_t w) { return tried.count(w) > 0; });
      if (!tried.count(worker) || all_tried) {
        pick = it;
        break;
      }
    }
    if (pick == queue_.end()) continue;
    const TaskRef ref = *pick;
    queue_.erase(pick);
    ++jobs_.at(ref.job_id).attempts[ref.task_id];
    Hand(worker, ref, now_s);
    out.emplace_back(worker, MakeTask(ref));
  }
  return out;
}

wire::Task EvalScheduler::MakeTask(const TaskRef& ref) const {
  const Job& job = jobs_.at(ref.job_id);
  wire::Task task;
  task.set_job_id(ref.job_id);
  task.set_task_id(ref.task_id);
  task.set_agent(job.out.spec.agent);
  task.set_route_set(job.out.spec.route_set);
  task.set_sample_actions(job.out.spec.sample_actions);
  if (job.out.spec.town_seed) task.set_town_seed(*job.out.spec.town_seed);
  for (size_t p : job.tasks[ref.task_id]) task.add_route_ids(job.out.spec.route_ids[p]);
  if (job.out.spec.agent == "policy") {
    *task.mutable_weights() = job.out.spec.weights;
    task.set_weights_version(job.out.spec.weights.version());
  }
  return task;
}

void EvalScheduler::Hand(uint32_t worker, const TaskRef& ref, double now_s) {
  Job& job = jobs_.at(ref.job_id);
  job.tried_by[ref.task_id].insert(worker);
  const double deadline = task_timeout_s_ > 0 ? now_s + task_timeout_s_ : 1e300;
  in_flight_[worker] = {ref, deadline};
  job.out.workers_used.insert(worker);
}

std::vector<std::pair<uint32_t, wire::Task>> EvalScheduler::AssignBackups(
    const std::vector<uint32_t>& eligible, double now_s) {
  std::vector<std::pair<uint32_t, wire::Task>> out;
  if (!queue_.empty()) return out;  // queued tasks come first (Assign)
  std::set<std::pair<uint64_t, uint32_t>> held_twice;
  std::map<std::pair<uint64_t, uint32_t>, int> holders;
  for (const auto& [worker, flight] : in_flight_)
    ++holders[{flight.ref.job_id, flight.ref.task_id}];
  for (uint32_t worker : eligible) {
    if (busy(worker) || overdue_.count(worker)) continue;
    for (const auto& [key, count] : holders) {
      if (count > 1 || held_twice.count(key)) continue;
      auto job = jobs_.find(key.first);
      if (job == jobs_.end() || !TaskOpen(job->second, key.second) ||
          job->second.tried_by[key.second].count(worker))
        continue;
      const TaskRef ref{key.first, key.second};
      held_twice.insert(key);
      Hand(worker, ref, now_s);
      out.emplace_back(worker, MakeTask(ref));
      break;
    }
  }
  return out;
}

std::vector<EvalScheduler::HeldTask> EvalScheduler::InFlight() const {
  std::vector<HeldTask> out;
  for (const auto& [worker, flight] : in_flight_)
    out.push_back({{worker, flight.ref.job_id, flight.ref.task_id}, flight.deadline_s});
  return out;
}

bool EvalScheduler::Fail(uint64_t job_id, const std::string& error) {
  auto it = jobs_.find(job_id);
  if (it == jobs_.end()) return false;
  it->second.out.error = error;
  Finish(job_id);
  return true;
}

std::vector<EvalScheduler::LateTask> EvalScheduler::Expire(double now_s) {
  std::vector<std::pair<uint32_t, TaskRef>> late;
  std::vector<LateTask> out;
  for (const auto& [worker, flight] : in_flight_)
    if (now_s >= flight.deadline_s) late.emplace_back(worker, flight.ref);
  for (const auto& [worker, ref] : late) {
    out.push_back({worker, ref.job_id, ref.task_id});
    in_flight_.erase(worker);
    overdue_[worker] = ref;  // still flying it, or gone quiet: nothing new until it answers
    char reason[128];
    std::snprintf(reason, sizeof reason, "worker %u did not answer within %.0f s", worker,
                  task_timeout_s_);
    Retry(ref, reason);
  }
  return out;
}

void EvalScheduler::Retry(const TaskRef& ref, const std::string& reason) {
  auto it = jobs_.find(ref.job_id);
  if (it == jobs_.end()) return;
  Job& job = it->second;
  if (!TaskOpen(job, ref.task_id)) return;  // its routes have results after all
  if (job.attempts[ref.task_id] >= max_task_attempts_) {
    job.out.error = "task " + std::to_string(ref.task_id) + " of job " +
                    std::to_string(ref.job_id) + " (" + RoutesOf(job, ref.task_id) + ") failed " +
                    std::to_string(job.attempts[ref.task_id]) +
                    " times (eval.max_task_attempts); the last: " + reason;
    Finish(ref.job_id);
    return;
  }
  ++job.out.tasks_retried;
  queue_.push_front(ref);
}

Status EvalScheduler::OnResult(uint32_t worker_id, const wire::TaskResult& result) {
  TaskRef ref{result.job_id(), result.task_id()};
  auto flight = in_flight_.find(worker_id);
  const bool was_in_flight = flight != in_flight_.end() &&
                             flight->second.ref.job_id == result.job_id() &&
                             flight->second.ref.task_id == result.task_id();
  auto late = overdue_.find(worker_id);
  const bool was_late = late != overdue_.end() && late->second.job_id == result.job_id() &&
                        late->second.task_id == result.task_id();
  // Only the worker a task was handed to may answer it: anyone else's result (e.g. a forged
  // 100% for the periodic check behind best.pb) is refused before it touches the job.
  if (!was_in_flight && !was_late)
    return Status::InvalidArgument("task result for task " + std::to_string(result.task_id()) +
                                   " of job " + std::to_string(result.job_id()) +
                                   ", which worker " + std::to_string(worker_id) +
                                   " does not hold");
  if (was_in_flight) in_flight_.erase(flight);
  if (was_late) overdue_.erase(late);  // it answered: it may take tasks again
  auto it = jobs_.find(result.job_id());
  if (it == jobs_.end()) return Status::Ok();
  Job& job = it->second;
  if (result.task_id() >= job.tasks.size())
    return Status::InvalidArgument("task result for task " + std::to_string(result.task_id()) +
                                   " of job " + std::to_string(result.job_id()) + ", which has " +
                                   std::to_string(job.tasks.size()));
  const std::string worker = "worker " + std::to_string(worker_id);
  if (!result.error().empty()) {
    if (was_in_flight) Retry(ref, worker + ": " + result.error());
    return Status::Ok();
  }
  Status status;
  const auto& positions = job.tasks[result.task_id()];
  if (result.results_size() != static_cast<int>(positions.size()))
    status = Status::InvalidArgument("task result with " + std::to_string(result.results_size()) +
                                     " routes, the task has " + std::to_string(positions.size()));
  for (int i = 0; status.ok() && i < result.results_size(); ++i) {
    const auto& r = result.results(i);
    if (r.route_id() != job.out.spec.route_ids[positions[i]])
      status = Status::InvalidArgument("task result for route " + std::to_string(r.route_id()) +
                                       ", the task's route " + std::to_string(i) + " is " +
                                       std::to_string(job.out.spec.route_ids[positions[i]]));
    else
      status = CheckWireRouteResult(r).WithContext("task result");
  }
  if (!status.ok()) {
    if (was_in_flight) Retry(ref, worker + " sent a result that does not fit: " + status.message());
    return status;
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
  overdue_.erase(worker_id);
  auto flight = in_flight_.find(worker_id);
  if (flight == in_flight_.end()) return;
  const TaskRef ref = flight->second.ref;
  in_flight_.erase(flight);
  auto job = jobs_.find(ref.job_id);
  if (job == jobs_.end() || !TaskOpen(job->second, ref.task_id)) return;
  if (job->second.attempts[ref.task_id] >= max_task_attempts_) {
    Retry(ref, "worker " + std::to_string(worker_id) + " was lost");  // fails the job
    return;
  }
  ++job->second.out.tasks_reassigned;
  queue_.push_front(ref);
}

void EvalScheduler::Finish(uint64_t job_id) {
  auto it = jobs_.find(job_id);
  Job& job = it->second;
  if (job.out.error.empty())
    for (auto& r : job.results) job.out.results.push_back(std::move(*r));
  // Workers still flying this job's tasks stay busy until they answer, are lost, or their
  // deadline passes.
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
