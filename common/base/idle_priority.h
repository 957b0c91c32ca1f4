// Background work that must not slow the foreground: the calling thread drops to Linux's
// SCHED_IDLE policy, so the scheduler runs it only when no normal thread wants the core. A
// training worker flies the learner's periodic check this way while its collector waits for
// weights (sync A2C leaves each worker core idle for part of every iteration).
#pragma once

namespace dronerl {

// True when the calling thread now runs at idle priority (an unprivileged thread may always
// lower its own). Threads it starts afterwards inherit the policy.
bool RunThisThreadAtIdlePriority();

}  // namespace dronerl
