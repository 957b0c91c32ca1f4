// The learner's status in Prometheus's text exposition format (version 0.0.4): counters
// (*_total), gauges, per-worker and per-phase labels. A pure function of a status snapshot,
// so the metrics server's thread renders it without touching the learner's state.
#pragma once

#include <cstdint>
#include <string>

#include "common/wire/wire.h"

namespace dronerl {

// What the process knows of itself at scrape time (not in the status report).
struct ProcessFigures {
  int64_t resident_memory_bytes = 0;
};

// Reads this process's resident set size from /proc/self/statm (0 where unreadable).
ProcessFigures ReadProcessFigures();

// Every metric, each with # HELP and # TYPE lines; label values escaped as the format asks.
std::string PrometheusText(const wire::StatusReport& report, const ProcessFigures& process);

}  // namespace dronerl
