// BuildStatusReport: the learner's counters, each worker's row and the security counts copied
// into one StatusReport.
#include "learner/status_builder.h"

#include <google/protobuf/util/json_util.h>

#include "common/base/build_info.h"
#include "common/base/resident_memory.h"

namespace dronerl {

const char* LearnerStateName(LearnerState state) {
  switch (state) {
    case LearnerState::kWaitingForWorkers:
      return "waiting_for_workers";
    case LearnerState::kTraining:
      return "training";
    case LearnerState::kServing:
      return "serving";
    case LearnerState::kDone:
      return "done";
  }
  return "unknown";
}

const char* RoleName(wire::Role role) {
  switch (role) {
    case wire::ROLE_TRAIN:
      return "train";
    case wire::ROLE_EVAL:
      return "eval";
    default:
      return "any";
  }
}

wire::StatusReport BuildStatusReport(const LearnerStatusInputs& in) {
  const TrainingSession& session = *in.session;
  wire::StatusReport report;
  report.set_state(LearnerStateName(in.state));
  report.set_build(std::string(BuildLine()));
  report.set_iteration(static_cast<uint32_t>(session.iterations()));
  report.set_policy_version(static_cast<uint32_t>(session.version()));
  report.set_env_steps(static_cast<double>(session.env_steps()));
  report.set_steps_per_sec(in.steps_per_sec);
  report.set_episodes(static_cast<double>(session.episodes()));
  report.set_success_rate(session.window().success_rate());
  report.set_mean_return(session.window().mean_return());
  report.set_last_checkpoint(session.last_checkpoint());
  report.set_last_checkpoint_error(session.last_checkpoint_error());
  report.set_last_metrics_error(session.last_metrics_error());
  report.set_bad_messages(in.bad_messages);
  report.set_skipped_updates(static_cast<double>(session.skipped_updates()));
  report.set_run_dir(in.run_dir);
  report.set_uptime_s(in.uptime_s);
  *report.mutable_iteration_us() = *in.iteration_us;
  report.set_stragglers_preempted(static_cast<double>(in.stragglers_preempted));
  report.set_rows_per_iteration(in.rows_per_iteration);
  report.set_rollout_spread_us_p50(in.rollout_spread_us_p50);
  report.set_rollout_spread_us_p99(in.rollout_spread_us_p99);
  report.set_rss_mib(static_cast<double>(SelfResidentKb()) / 1024.0);
  uint32_t alive = 0;
  for (const auto& [id, w] : in.registry->workers()) {
    auto* s = report.add_workers();
    s->set_id(id);
    s->set_host(w.host);
    s->set_role(RoleName(w.role));
    s->set_alive(w.alive);
    s->set_last_heartbeat_ms(static_cast<double>(in.now_ms - w.last_heard_ms));
    s->set_env_steps(static_cast<double>(w.env_steps));
    s->set_rollouts_dropped(w.rollouts_dropped);
    s->set_envs(w.envs);
    s->set_pid(w.pid);
    s->set_key(w.key);
    s->set_lagging(w.lagging);
    s->set_missed_barriers(w.missed_barriers);
    s->set_barriers_missed(w.barriers_missed_total);
    s->set_rss_mib(static_cast<double>(w.rss_kb) / 1024.0);
    s->set_preempted(w.preempted);
    s->set_task_lagging(w.task_lagging);
    s->set_tasks_expired(w.tasks_expired);
    s->set_hellos(w.hellos);
    alive += w.alive;
  }
  report.set_workers_alive(alive);
  if (in.bad_peers)
    for (const auto& [routing_id, bad] : *in.bad_peers) {
      auto* p = report.add_bad_peers();
      p->set_peer(routing_id.empty() ? "(unknown)" : PeerName(routing_id));
      p->set_worker_id(bad.worker_id);
      p->set_count(static_cast<double>(bad.count));
      p->set_last_reason(bad.last_reason);
      p->set_last_ms_ago(static_cast<double>(in.now_ms - bad.last_ms));
    }
  report.set_eval_jobs_held(in.eval_jobs_held);
  report.set_eval_jobs_refused(in.eval_jobs_refused);
  const LearnerSecurity& security = *in.security;
  const auto counts = security.counts();
  auto* out = report.mutable_security();
  out->set_enabled(security.enabled());
  out->set_allowed_keys(static_cast<uint32_t>(security.allowed_key_count()));
  out->set_client_keys(static_cast<uint32_t>(security.client_key_count()));
  out->set_admitted(static_cast<double>(counts.admitted));
  out->set_refused(static_cast<double>(counts.refused()));
  out->set_refused_key(static_cast<double>(counts.refused_key));
  out->set_refused_handshake(static_cast<double>(counts.refused_handshake));
  out->set_status_access(security.status_access());
  return report;
}

std::string StatusReportJson(const wire::StatusReport& report) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(report, &json, options);
  return json;
}

}  // namespace dronerl
