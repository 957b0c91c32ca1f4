// The resident memory (RSS) of a process, from Linux's /proc, for the status and benchmarks.
#pragma once

#include <sys/types.h>

#include <cstdint>

namespace dronerl {

// This process's resident set in kB (VmRSS), or -1 where /proc cannot be read.
int64_t SelfResidentKb();
// Another process's VmRSS in kB, or -1 (gone, or /proc unreadable).
int64_t ResidentKbOf(pid_t pid);
// The peak resident set (VmHWM) of `pid` in kB, or -1.
int64_t PeakResidentKbOf(pid_t pid);

}  // namespace dronerl
