// ThreadTeam: one atomic ticket announces a batch and hands out its tasks; the caller runs
// tasks too and then waits until every task is done (a helper still asleep has claimed none).
#include "common/base/thread_team.h"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace dronerl {
namespace {

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spinning is bounded in time (a PAUSE costs 10 to 140 cycles, depending on the CPU): with
// more runnable threads than cores a spinner can hold the core a busy member needs, so after
// this long it backs off. Inside an update the gaps between batches are a few microseconds.
constexpr auto kSpinBudget = std::chrono::microseconds(200);

// Spins (a PAUSE at a time) while `busy()` holds and the budget lasts; true if busy() ended.
template <class Busy>
bool SpinWhile(Busy busy) {
  const auto deadline = std::chrono::steady_clock::now() + kSpinBudget;
  for (int i = 0; busy(); ++i) {
    CpuRelax();
    if ((i & 63) == 63 && std::chrono::steady_clock::now() > deadline) return false;
  }
  return true;
}

constexpr uint64_t MakeTicket(uint32_t generation, uint32_t count) {
  return (uint64_t{generation} << 32) | (uint64_t{count} << 16);
}
constexpr uint32_t TicketGeneration(uint64_t t) {
  return static_cast<uint32_t>(t >> 32);
}
constexpr uint32_t TicketCount(uint64_t t) {
  return static_cast<uint32_t>(t >> 16) & 0xffff;
}
constexpr uint32_t TicketNext(uint64_t t) {
  return static_cast<uint32_t>(t) & 0xffff;
}

}  // namespace

int ThreadTeam::Resolve(int threads) {
  if (threads < 0) throw std::invalid_argument("ThreadTeam: threads must be >= 0");
  return threads > 0 ? threads : AvailableCores();
}

int ThreadTeam::AvailableCores() {
  // Under Slurm the job step's CPUs are what it asked for, whatever the node has.
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) {
    char* end = nullptr;
    const long cpus = std::strtol(slurm, &end, 10);
    if (end != slurm && *end == '\0' && cpus > 0 && cpus <= 0xffff) return static_cast<int>(cpus);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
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

void ThreadTeam::RunTasks(uint32_t generation) {
  uint64_t t = ticket_.load(std::memory_order_acquire);
  while (TicketGeneration(t) == generation && TicketNext(t) < TicketCount(t)) {
    if (!ticket_.compare_exchange_weak(t, t + 1, std::memory_order_acq_rel)) continue;
    try {
      (*task_)(static_cast<int>(TicketNext(t)));
    } catch (...) {
      std::lock_guard lock(mu_);
      if (!error_) error_ = std::current_exception();
    }
    done_.fetch_add(1, std::memory_order_acq_rel);
    t = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadTeam::ForEach(int count, const std::function<void(int)>& task) {
  if (count <= 0) return;
  if (count > 0xffff) throw std::invalid_argument("ThreadTeam::ForEach: at most 65535 tasks");
  if (helpers_.empty() || count == 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  task_ = &task;
  done_.store(0, std::memory_order_relaxed);
  uint32_t generation;
  {
    std::lock_guard lock(mu_);  // a helper about to sleep sees the new batch
    generation = ++generation_;
    ticket_.store(MakeTicket(generation, static_cast<uint32_t>(count)), std::memory_order_release);
  }
  wake_.notify_all();  // cheap when nobody sleeps
  RunTasks(generation);
  auto unfinished = [&] { return done_.load(std::memory_order_acquire) != count; };
  if (!SpinWhile(unfinished))  // a helper is finishing its task, descheduled perhaps
    while (unfinished()) std::this_thread::yield();
  std::exception_ptr error;
  {
    std::lock_guard lock(mu_);
    error = std::exchange(error_, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

void ThreadTeam::HelperLoop() {
  uint32_t seen = 0;
  unsigned seen_burst = 0;
  auto current = [this] { return TicketGeneration(ticket_.load(std::memory_order_acquire)); };
  for (;;) {
    bool may_spin = true;  // once per wake-up: spin for the budget, then sleep
    while (current() == seen && !stop_.load()) {
      if (may_spin && spinning_.load(std::memory_order_relaxed)) {
        may_spin = false;
        if (SpinWhile([&] {
              return current() == seen && !stop_.load() &&
                     spinning_.load(std::memory_order_relaxed);
            }))
          continue;
      }
      std::unique_lock lock(mu_);
      wake_.wait(lock, [&] {
        return stop_.load() || current() != seen ||
               (spinning_.load() && burst_starts_ != seen_burst);
      });
      seen_burst = burst_starts_;
      may_spin = true;
    }
    if (stop_.load()) return;
    seen = current();
    RunTasks(seen);
  }
}

}  // namespace dronerl
