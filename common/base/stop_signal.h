// SIGINT/SIGTERM/SIGHUP as a stop request for a long-running program (the learner, a worker): the
// handler only sets a flag the program's loop polls, so shutdown runs on the main thread.
#pragma once

#include <atomic>

namespace dronerl {

// Installs the handlers (and ignores SIGPIPE) and returns the flag they set. Call once, early
// in main(); the flag lives for the whole process.
const std::atomic<bool>& InstallStopSignals();

}  // namespace dronerl
