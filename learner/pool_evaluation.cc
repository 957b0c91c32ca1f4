// PoolEvaluation: job validation, worker eligibility, replies, and the periodic evaluation
// (pool job, beside training, or a local thread).
#include "learner/pool_evaluation.h"

#include <spdlog/spdlog.h>

#include <numeric>

#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"
#include "common/base/log_text.h"
#include "common/rl/policy_weights.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

// Routes per task: small enough that a lost worker costs little and the last tasks spread
// over the pool, large enough that a task's weights and round trip are a small overhead.
constexpr int kRoutesPerTask = 10;
constexpr size_t kMaxJobRoutes = 1'000'000;

double SuccessRate(const std::vector<wire::RouteResult>& results) {
  if (results.empty()) return 0.0;
  int reached = 0;
  for (const auto& r : results) reached += r.outcome() == static_cast<int>(Outcome::kSuccess);
  return static_cast<double>(reached) / static_cast<double>(results.size());
}

}  // namespace

PoolEvaluation::PoolEvaluation(const Config& config, SendFn send)
    : config_(config),
      send_(std::move(send)),
      scheduler_(kRoutesPerTask, config.eval.task_timeout_s, config.eval.max_task_attempts,
                 config.env.swarm.drones) {}

PoolEvaluation::~PoolEvaluation() {
  if (local_.joinable()) local_.join();
}

void PoolEvaluation::OnJobRequest(const std::string& client, const wire::EvalJob& job,
                                  const wire::Weights& current, double now_s) {
  std::string error;
  const int set_size = job.route_set() == "eval"    ? config_.env.routes.eval_routes
                       : job.route_set() == "train" ? config_.env.routes.train_routes
                                                    : -1;
  if (job.agent() != "policy" && job.agent() != "astar") {
    error = "unknown agent '" + job.agent() + "' (policy or astar)";
  } else if (set_size < 0) {
    error = "unknown route set '" + job.route_set() + "' (eval or train)";
  } else if (config_.env.kind != "drone") {
    error = "this learner trains env '" + config_.env.kind + "': no drone routes to fly";
  } else if (job.route_ids().empty() || static_cast<size_t>(job.route_ids_size()) > kMaxJobRoutes) {
    error = "a job needs 1 to 1000000 route ids";
  } else {
    for (int id : job.route_ids())
      if (id < 0 || id >= set_size) {
        error = "route " + std::to_string(id) + " is not in the " + job.route_set() + " set (" +
                std::to_string(set_size) + " routes)";
        break;
      }
  }
  if (error.empty()) error = BoundRefusal(client, static_cast<size_t>(job.route_ids_size()));
  if (!error.empty()) {
    Refuse(client, error);
    return;
  }
  EvalJobSpec spec;
  spec.agent = job.agent();
  spec.route_set = job.route_set();
  spec.sample_actions = job.sample_actions();
  if (job.has_town_seed()) spec.town_seed = job.town_seed();
  spec.route_ids.assign(job.route_ids().begin(), job.route_ids().end());
  if (spec.agent == "policy") spec.weights = job.has_weights() ? job.weights() : current;
  spec.client = client;
  const size_t routes = spec.route_ids.size();
  const uint64_t id = scheduler_.Submit(std::move(spec), now_s);
  client_jobs_[id] = {client, routes, now_s + config_.eval.job_deadline_s};
  ++jobs_by_client_[client];
  client_routes_ += routes;
  spdlog::info("evaluation job {}: {} on {} {} routes", id, EscapeForLog(job.agent()), routes,
               EscapeForLog(job.route_set()));
}

void PoolEvaluation::Refuse(const std::string& client, const std::string& error) {
  wire::Envelope reply;
  reply.mutable_eval_job_result()->set_error(error);
  send_(client, reply);
  if (jobs_refused_++ == 0 || jobs_refused_ % 1000 == 0)  // a flood logs a line per 1000
    spdlog::warn("evaluation job refused ({} so far): {}", jobs_refused_, EscapeForLog(error));
}

std::string PoolEvaluation::BoundRefusal(const std::string& client, size_t routes) const {
  const auto& e = config_.eval;
  auto mine = jobs_by_client_.find(client);
  if (mine != jobs_by_client_.end() && mine->second >= e.max_jobs_per_client)
    return "this client has " + std::to_string(mine->second) +
           " jobs unfinished (eval.max_jobs_per_client " + std::to_string(e.max_jobs_per_client) +
           "): send the next one when one has ended";
  if (client_jobs_.size() >= static_cast<size_t>(e.max_queued_jobs))
    return "the learner holds " + std::to_string(client_jobs_.size()) +
           " jobs (eval.max_queued_jobs " + std::to_string(e.max_queued_jobs) + "): try later";
  if (client_routes_ + routes > static_cast<size_t>(e.max_queued_routes))
    return "the job's " + std::to_string(routes) + " routes and the " +
           std::to_string(client_routes_) + " queued exceed eval.max_queued_routes " +
           std::to_string(e.max_queued_routes);
  return "";
}

void PoolEvaluation::ForgetClientJob(uint64_t job_id) {
  auto it = client_jobs_.find(job_id);
  if (it == client_jobs_.end()) return;
  client_routes_ -= it->second.routes;
  auto mine = jobs_by_client_.find(it->second.client);
  if (mine != jobs_by_client_.end() && --mine->second <= 0) jobs_by_client_.erase(mine);
  client_jobs_.erase(it);
}

std::vector<uint32_t> PoolEvaluation::WithoutTaskLaggards(const WorkerRegistry& registry,
                                                          std::vector<uint32_t> ids) {
  bool anyone_keeps_time = false;  // a live worker that is not lagging, busy or not
  for (const auto& [id, w] : registry.workers())
    anyone_keeps_time |= w.alive && w.ready && !w.task_lagging;
  if (!anyone_keeps_time) return ids;  // every one lags: a slow worker beats no worker
  std::vector<uint32_t> kept;
  for (uint32_t id : ids)
    if (!registry.workers().at(id).task_lagging) kept.push_back(id);
  return kept;
}

void PoolEvaluation::NoteLate(WorkerRegistry& registry,
                              const std::vector<EvalScheduler::LateTask>& late, uint64_t tag) {
  for (const auto& t : late) {
    WorkerRecord* w = registry.Find(t.worker_id);
    if (!w) continue;
    ++w->tasks_expired;
    if (w->task_lagging) continue;
    w->task_lagging = true;
    w->late_job_id = tag | t.job_id;
    w->late_task_id = t.task_id;
    spdlog::warn(
        "worker {} lagging for tasks: task {} of job {} not answered within its deadline; it "
        "went to another worker, and this one gets no task until it answers",
        t.worker_id, t.task_id, t.job_id);
  }
}

Status PoolEvaluation::OnTaskResult(WorkerRecord& worker, const wire::TaskResult& result) {
  if (worker.task_lagging && result.job_id() == worker.late_job_id &&
      result.task_id() == worker.late_task_id) {
    worker.task_lagging = false;  // it answered its late task: it may take tasks again
    spdlog::info("worker {} answered its late task: it takes tasks again", worker.id);
  }
  if (auto older = older_beside_.find(worker.id); older != older_beside_.end() &&
                                                  older->second.task.job_id == result.job_id() &&
                                                  older->second.task.task_id == result.task_id())
    older_beside_.erase(older);  // an earlier check's task, answered: no longer busy
  if ((result.job_id() & kBesideTag) == 0) return scheduler_.OnResult(worker.id, result);
  if ((result.job_id() & ~uint64_t{0xffffffff}) != BesideTag()) return Status::Ok();  // older
  wire::TaskResult untagged = result;
  untagged.set_job_id(result.job_id() & 0xffffffff);
  return beside_.OnResult(worker.id, untagged);
}

void PoolEvaluation::OnIteration(int64_t iteration) {
  const int every = config_.eval.every_iters;
  if (every <= 0 || iteration % every != 0 || config_.env.kind != "drone") return;
  if (due_) return;  // cannot happen: no update while a check is due
  due_ = true;
  if (periodic_job_ != 0 || beside_job_ != 0 || local_.joinable())
    spdlog::info("periodic evaluation at iteration {}: training waits for the previous one",
                 iteration);
}

bool PoolEvaluation::StartIfDue(const wire::Weights& weights, WorkerRegistry& registry,
                                double now_s) {
  if (!due_ || periodic_job_ != 0 || beside_job_ != 0 || local_.joinable()) return false;
  due_ = false;
  int eval_workers = 0, trainers = 0;
  for (const auto& [id, w] : registry.workers()) {
    if (!w.alive || !w.ready) continue;
    eval_workers += w.role == wire::ROLE_EVAL;
    trainers += w.role != wire::ROLE_EVAL;
  }
  if (eval_workers == 0 && trainers == 0) return StartLocal(weights);
  ++checks_started_;
  EvalJobSpec spec;
  spec.agent = "policy";
  spec.route_set = "train";
  spec.sample_actions = config_.eval.sample_actions;
  spec.route_ids.resize(PeriodicRouteCount());
  std::iota(spec.route_ids.begin(), spec.route_ids.end(), 0);
  spec.weights = weights;
  if (eval_workers > 0) {
    periodic_job_ = scheduler_.Submit(std::move(spec), now_s, /*ahead=*/true);
    return true;
  }
  // A few tasks per worker: a worker with more idle time (its envs finish sooner) takes more.
  const int routes = static_cast<int>(spec.route_ids.size());
  for (EvalScheduler::HeldTask held : beside_.InFlight()) {  // the last check's silent holders
    held.task.job_id |= BesideTag();
    older_beside_[held.task.worker_id] = held;
  }
  beside_ = EvalScheduler(std::max(kRoutesPerTask, (routes + 4 * trainers - 1) / (4 * trainers)),
                          config_.eval.background_task_timeout_s, config_.eval.max_task_attempts,
                          config_.env.swarm.drones);
  beside_generation_ = (beside_generation_ + 1) & 0x7fffffff;
  beside_job_ = beside_.Submit(std::move(spec), now_s);
  return true;
}

int PoolEvaluation::PeriodicRouteCount() const {
  return std::min(config_.eval.routes_during_training, config_.env.routes.train_routes);
}

bool PoolEvaluation::StartLocal(const wire::Weights& weights) {
  auto policy = std::make_shared<PolicySnapshot>();
  if (const Status s = FromProto(weights.policy(), policy.get()); !s.ok()) {
    spdlog::warn("periodic evaluation skipped: {}", EscapeForLog(s.message()));
    return false;
  }
  local_done_ = false;
  const int count = PeriodicRouteCount();
  local_ = std::thread([this, policy, count] {
    double rate = 0.0;
    try {
      std::vector<int> ids(count);
      std::iota(ids.begin(), ids.end(), 0);
      const auto results = FlyRoutes(SharedWorld(config_.env), "train", ids, 1, [&] {
        return std::make_unique<PolicyAgent>(policy, config_.eval.sample_actions);
      });
      int reached = 0;
      for (const auto& r : results) reached += r.outcome == Outcome::kSuccess;
      rate = count > 0 ? static_cast<double>(reached) / count : 0.0;
    } catch (const std::exception& e) {
      spdlog::warn("periodic evaluation failed: {}", e.what());
      rate = -1.0;
    }
    local_success_ = rate;
    local_done_ = true;
  });
  return true;
}

std::optional<double> PoolEvaluation::TakeLocalResult(bool wait) {
  if (!local_.joinable() || (!wait && !local_done_.load())) return std::nullopt;
  local_.join();
  if (local_success_ < 0) return std::nullopt;
  spdlog::info("periodic evaluation (in the learner): success {:.1f}%", 100.0 * local_success_);
  return local_success_;
}

std::optional<double> PoolEvaluation::Tick(WorkerRegistry& registry, bool training, double now_s) {
  std::optional<double> periodic = TakeLocalResult(/*wait=*/false);
  for (auto it = client_jobs_.begin(); it != client_jobs_.end(); ++it)
    if (now_s >= it->second.deadline_s)  // finished below, with the error as its reply
      (void)scheduler_.Fail(it->first, "not finished within eval.job_deadline_s (" +
                                           fmt::format("{:.0f}", config_.eval.job_deadline_s) +
                                           " s): dropped");
  std::vector<uint32_t> eligible;
  for (const auto& [id, w] : registry.workers())
    if (w.alive && w.ready && (!training || w.role == wire::ROLE_EVAL) && !beside_.busy(id))
      eligible.push_back(id);
  eligible = WithoutTaskLaggards(registry, std::move(eligible));
  NoteLate(registry, scheduler_.Expire(now_s), 0);
  std::vector<EvalScheduler::LateTask> older_late;
  for (auto it = older_beside_.begin(); it != older_beside_.end();) {
    if (now_s < it->second.deadline_s) {
      ++it;
      continue;
    }
    older_late.push_back(it->second.task);  // job id tagged already
    it = older_beside_.erase(it);
  }
  NoteLate(registry, older_late, 0);
  for (auto& [worker_id, task] : scheduler_.Assign(eligible, now_s)) {
    wire::Envelope envelope;
    *envelope.mutable_task() = std::move(task);
    send_(registry.Find(worker_id)->routing_id, envelope);
  }
  if (beside_job_ != 0) {  // any live worker, training or not, may fly its tasks
    std::vector<uint32_t> all;
    for (const auto& [id, w] : registry.workers())
      if (w.alive && w.ready && !scheduler_.busy(id) && !older_beside_.count(id)) all.push_back(id);
    all = WithoutTaskLaggards(registry, std::move(all));
    NoteLate(registry, beside_.Expire(now_s), BesideTag());
    auto tasks = beside_.Assign(all, now_s);
    if (due_) {  // training waits for this check: fly what is in flight a second time
      auto backups = beside_.AssignBackups(all, now_s);
      for (auto& b : backups) tasks.push_back(std::move(b));
    }
    for (auto& [worker_id, task] : tasks) {
      wire::Envelope envelope;
      task.set_job_id(BesideTag() | task.job_id());
      task.set_background(true);
      *envelope.mutable_task() = std::move(task);
      send_(registry.Find(worker_id)->routing_id, envelope);
    }
    for (FinishedEvalJob& job : beside_.TakeFinished()) {
      beside_job_ = 0;
      if (job.error.empty()) periodic = SuccessRate(job.results);
      spdlog::info(
          "periodic evaluation (beside training, check {}): {} routes in {:.2f} s on {} "
          "workers, {}",
          checks_started_, job.results.size(), now_s - job.started_s, job.workers_used.size(),
          job.error.empty() ? fmt::format("success {:.1f}%", 100.0 * *periodic)
                            : "failed: " + EscapeForLog(job.error));
    }
  }
  for (const auto& p : scheduler_.TakeProgress()) {
    if (p.client.empty()) continue;  // the learner's own periodic evaluation
    wire::Envelope progress;
    auto* body = progress.mutable_eval_job_progress();
    body->set_job_id(p.job_id);
    body->set_routes_done(p.routes_done);
    body->set_routes_total(p.routes_total);
    send_(p.client, progress);
  }
  for (FinishedEvalJob& job : scheduler_.TakeFinished()) {
    ForgetClientJob(job.job_id);
    const double wall = now_s - job.started_s;
    if (job.job_id == periodic_job_) {
      periodic_job_ = 0;
      if (job.error.empty()) periodic = SuccessRate(job.results);
      spdlog::info("periodic evaluation (pool job {}): {} routes in {:.1f} s on {} workers, {}",
                   job.job_id, job.results.size(), wall, job.workers_used.size(),
                   job.error.empty() ? fmt::format("success {:.1f}%", 100.0 * *periodic)
                                     : "failed: " + EscapeForLog(job.error));
      continue;
    }
    wire::Envelope reply;
    auto* r = reply.mutable_eval_job_result();
    r->set_job_id(job.job_id);
    r->set_error(job.error);
    for (auto& route : job.results) *r->add_results() = std::move(route);
    r->set_config_yaml(ConfigToYaml(config_));
    r->set_wall_s(wall);
    r->set_workers_used(static_cast<uint32_t>(job.workers_used.size()));
    r->set_tasks_reassigned(job.tasks_reassigned);
    r->set_duplicates_ignored(job.duplicates_ignored);
    send_(job.spec.client, reply);
    spdlog::info(
        "evaluation job {} done: {} routes in {:.1f} s on {} workers ({} tasks reassigned, {} "
        "duplicate results ignored){}",
        job.job_id, job.results.size(), wall, job.workers_used.size(), job.tasks_reassigned,
        job.duplicates_ignored, job.error.empty() ? "" : "; failed: " + EscapeForLog(job.error));
  }
  return periodic;
}

}  // namespace dronerl
