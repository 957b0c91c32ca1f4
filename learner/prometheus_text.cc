// PrometheusText: one family at a time, HELP and TYPE first, then its samples.
#include "learner/prometheus_text.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <fstream>

namespace dronerl {
namespace {

std::string Number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;  // the shortest exact form
  return std::string(buf, end);
}

// Label values escape backslash, double quote and newline.
std::string Escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

class Writer {
 public:
  void Family(const char* name, const char* type, const char* help) {
    text_ += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
  }
  void Sample(const char* name, double value, const std::string& labels = "") {
    text_ += name;
    if (!labels.empty()) text_ += "{" + labels + "}";
    text_ += " " + Number(value) + "\n";
  }
  void One(const char* name, const char* type, const char* help, double value) {
    Family(name, type, help);
    Sample(name, value);
  }
  std::string Take() { return std::move(text_); }

 private:
  std::string text_;
};

std::string Label(const char* key, const std::string& value) {
  return std::string(key) + "=\"" + Escape(value) + "\"";
}

}  // namespace

ProcessFigures ReadProcessFigures() {
  ProcessFigures p;
  std::ifstream statm("/proc/self/statm");
  long long size = 0, resident = 0;
  if (statm >> size >> resident) p.resident_memory_bytes = resident * sysconf(_SC_PAGESIZE);
  return p;
}

std::string PrometheusText(const wire::StatusReport& r, const ProcessFigures& process) {
  Writer w;
  w.One("dronerl_env_steps_total", "counter", "Env steps trained on.", r.env_steps());
  w.One("dronerl_iterations_total", "counter", "A2C updates done.", r.iteration());
  w.One("dronerl_episodes_total", "counter", "Training episodes finished.", r.episodes());
  w.One("dronerl_steps_per_second", "gauge", "Env steps per second, over the last ~2 s.",
        r.steps_per_sec());
  w.One("dronerl_policy_version", "gauge", "Version of the published weights.", r.policy_version());
  w.One("dronerl_workers_alive", "gauge", "Workers heartbeating.", r.workers_alive());
  w.One("dronerl_success_rate", "gauge", "Share of recent training episodes that reached.",
        r.success_rate());
  w.One("dronerl_mean_return", "gauge", "Mean return of recent training episodes.",
        r.mean_return());
  w.Family("dronerl_iteration_seconds", "gauge",
           "Mean seconds of an iteration's phases over the last second: wait (barrier open to "
           "complete), collect (the workers' own stepping), update, publish.");
  const auto& t = r.iteration_us();
  w.Sample("dronerl_iteration_seconds", t.waiting() * 1e-6, Label("phase", "wait"));
  w.Sample("dronerl_iteration_seconds", t.collect() * 1e-6, Label("phase", "collect"));
  w.Sample("dronerl_iteration_seconds", t.update() * 1e-6, Label("phase", "update"));
  w.Sample("dronerl_iteration_seconds", t.publish() * 1e-6, Label("phase", "publish"));
  w.One("dronerl_stragglers_preempted_total", "counter",
        "Preempts sent to barrier stragglers (cluster.sync_fraction).", r.stragglers_preempted());
  w.One("dronerl_rows_per_iteration", "gauge", "Mean env steps per update over the last second.",
        r.rows_per_iteration());
  w.Family("dronerl_rollout_spread_seconds", "gauge",
           "First to last accepted rollout of an iteration, over the last 1000 iterations.");
  w.Sample("dronerl_rollout_spread_seconds", r.rollout_spread_us_p50() * 1e-6,
           Label("quantile", "0.5"));
  w.Sample("dronerl_rollout_spread_seconds", r.rollout_spread_us_p99() * 1e-6,
           Label("quantile", "0.99"));
  w.One("dronerl_bad_messages_total", "counter", "Malformed messages counted and dropped.",
        r.bad_messages());
  w.One("dronerl_security_refused_total", "counter",
        "Connections refused by CURVE (keys not allowed, bad handshakes).", r.security().refused());
  w.Family("dronerl_worker_env_steps_total", "counter", "Env steps delivered, per worker.");
  for (const auto& worker : r.workers())
    w.Sample("dronerl_worker_env_steps_total", worker.env_steps(),
             Label("worker", std::to_string(worker.id())) + "," + Label("host", worker.host()));
  w.Family("dronerl_worker_alive", "gauge", "1 while a worker heartbeats, per worker.");
  for (const auto& worker : r.workers())
    w.Sample("dronerl_worker_alive", worker.alive() ? 1 : 0,
             Label("worker", std::to_string(worker.id())) + "," + Label("host", worker.host()) +
                 "," + Label("role", worker.role()));
  w.Family("dronerl_learner_state", "gauge", "1 for the learner's current state.");
  w.Sample("dronerl_learner_state", 1, Label("state", r.state()));
  w.One("dronerl_uptime_seconds", "gauge", "Seconds since the learner started.", r.uptime_s());
  w.One("dronerl_process_resident_memory_bytes", "gauge", "Resident memory of the learner.",
        static_cast<double>(process.resident_memory_bytes));
  return w.Take();
}

}  // namespace dronerl
