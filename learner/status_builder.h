// The learner's status report (proto/wire.proto StatusReport), answered as JSON on the status
// socket and the control socket, and fed to /metrics: built from a snapshot of what the
// learner's parts hold (the training session's counters, the worker table, the security
// counts, the loop's time split). Pure: reads its inputs, changes nothing.
#pragma once

#include <cstdint>
#include <string>

#include "common/net/socket_security.h"
#include "learner/control_dispatcher.h"
#include "learner/training_session.h"
#include "learner/worker_registry.h"
#include "wire.pb.h"

namespace dronerl {

// Where the learner is, as status reports it.
enum class LearnerState {
  kWaitingForWorkers,  // before the first barrier has enough live training workers
  kTraining,
  kServing,  // training is over; evaluation jobs only (cluster.serve_after_training)
  kDone,
};
const char* LearnerStateName(LearnerState state);  // "waiting_for_workers", "training", ...
const char* RoleName(wire::Role role);             // "train", "eval", "any"

// What the report is built from, at one moment.
struct LearnerStatusInputs {
  LearnerState state = LearnerState::kWaitingForWorkers;
  const TrainingSession* session = nullptr;
  const WorkerRegistry* registry = nullptr;
  const LearnerSecurity* security = nullptr;
  uint32_t bad_messages = 0;
  const std::map<std::string, BadPeerRecord>* bad_peers = nullptr;  // by routing id
  uint32_t eval_jobs_held = 0;     // outside evaluation jobs queued or flying
  uint32_t eval_jobs_refused = 0;  // in all
  double steps_per_sec = 0.0;
  const wire::IterationTimes* iteration_us = nullptr;  // the last window's means
  int64_t stragglers_preempted = 0;                    // Preempts sent, in all
  double rows_per_iteration = 0.0;                     // the last window's mean
  double rollout_spread_us_p50 = 0.0;                  // over the last 1000 iterations
  double rollout_spread_us_p99 = 0.0;
  std::string run_dir;
  double uptime_s = 0.0;
  int64_t now_ms = 0;  // for each worker's time since it was last heard
};

wire::StatusReport BuildStatusReport(const LearnerStatusInputs& in);

// The report as the status socket answers it: protobuf's JSON, every field printed, field
// names as in the schema.
std::string StatusReportJson(const wire::StatusReport& report);

}  // namespace dronerl
