#include "common/base/stop_signal.h"

#include <csignal>

namespace dronerl {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) {
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  std::signal(SIGHUP, OnStopSignal);  // a closed terminal or a supervisor's hang-up stops cleanly
  std::signal(SIGPIPE, SIG_IGN);
  return g_stop;
}

}  // namespace dronerl
