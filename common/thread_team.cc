// ThreadTeam: a generation counter announces a batch; tasks are handed out by an atomic index;
// the caller spins until the helpers have left the batch (they are running, so that is short).
#include "common/thread_team.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace dronerl {
namespace {

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spinning is bounded: with more runnable threads than cores a spinner can hold the core a
// busy member needs, so after this many pauses (some tens of microseconds) it backs off.
constexpr int kSpinPauses = 4000;

}  // namespace

int ThreadTeam::Resolve(int threads) {
  if (threads < 0) throw std::invalid_argument("ThreadTeam: threads must be >= 0");
  return threads > 0 ? threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadTeam::ThreadTeam(int threads) {
  threads = Resolve(threads);
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this] { HelperLoop(); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard lock(mu_);
    stop_.store(true);
  }
  wake_.notify_all();
  for (auto& t : helpers_) t.join();
}

ThreadTeam::Burst::Burst(ThreadTeam& team) : team_(team) {
  team_.SetSpinning(true);
}
ThreadTeam::Burst::~Burst() {
  team_.SetSpinning(false);
}

void ThreadTeam::SetSpinning(bool spinning) {
  if (helpers_.empty()) return;
  {
    std::lock_guard lock(mu_);
    spinning_.store(spinning);
    if (spinning) ++burst_starts_;
  }
  if (spinning) wake_.notify_all();  // sleeping helpers get up now, before the first batch
}

void ThreadTeam::RunTasks() {
  for (int i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) {
    try {
      (*task_)(i);
    } catch (...) {
      std::lock_guard lock(mu_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void ThreadTeam::ForEach(int count, const std::function<void(int)>& task) {
  if (count <= 0) return;
  if (helpers_.empty() || count == 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  task_ = &task;
  count_ = count;
  next_.store(0);
  busy_helpers_.store(static_cast<int>(helpers_.size()));
  {
    std::lock_guard lock(mu_);  // a helper about to sleep sees the new generation
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();  // cheap when nobody sleeps
  RunTasks();
  for (int spins = 0; busy_helpers_.load(std::memory_order_acquire) != 0;) {
    if (spins < kSpinPauses) {
      ++spins;
      CpuRelax();
    } else {
      std::this_thread::yield();
    }
  }
  std::exception_ptr error;
  {
    std::lock_guard lock(mu_);
    error = std::exchange(error_, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

void ThreadTeam::HelperLoop() {
  unsigned seen = 0;
  unsigned seen_burst = 0;
  for (;;) {
    int spins = 0;
    while (generation_.load(std::memory_order_acquire) == seen && !stop_.load()) {
      if (spinning_.load(std::memory_order_relaxed) && spins++ < kSpinPauses) {
        CpuRelax();
        continue;
      }
      std::unique_lock lock(mu_);
      wake_.wait(lock, [&] {
        return stop_.load() || generation_.load() != seen ||
               (spinning_.load() && burst_starts_ != seen_burst);
      });
      seen_burst = burst_starts_;
      spins = 0;
    }
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    RunTasks();
    busy_helpers_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

}  // namespace dronerl
