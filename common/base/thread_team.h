// A fixed team of threads that runs a batch of independent tasks and returns when all are done
// (the learner's update spreads over it while its workers wait for weights). The caller is
// the team's first member. Between batches the helpers sleep on a condition variable, so an
// idle team costs no CPU; inside a burst (several batches in quick succession, like one A2C
// update) they spin for a bounded while instead, because waking a sleeping thread costs ~20 us
// here.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dronerl {

class ThreadTeam {
 public:
  // `threads` >= 1 members in all; 0 means one per available core (AvailableCores).
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(helpers_.size()) + 1; }
  static int Resolve(int threads);  // 0 -> AvailableCores(); else `threads`
  // The cores this process may use: Slurm's --cpus-per-task (SLURM_CPUS_PER_TASK) when set,
  // else the CPUs of its affinity mask (taskset, cpusets), else the hardware threads; >= 1.
  static int AvailableCores();

  // Runs task(i) for every i in [0, count) and returns when all have finished. Which member
  // runs which i is unspecified, so a task writes only outputs of its own index (that keeps
  // results independent of the team's size). The first exception a task throws is rethrown
  // here after the batch.
  void ForEach(int count, const std::function<void(int)>& task);

  // While a Burst lives, idle helpers spin rather than sleep.
  class Burst {
   public:
    explicit Burst(ThreadTeam& team);
    ~Burst();
    Burst(const Burst&) = delete;
    Burst& operator=(const Burst&) = delete;

   private:
    ThreadTeam& team_;
  };

 private:
  void SetSpinning(bool spinning);
  void HelperLoop();
  void RunTasks(uint32_t generation);

  std::mutex mu_;
  std::condition_variable wake_;  // sleeping helpers: a new batch, a burst, or stop
  const std::function<void(int)>* task_ = nullptr;  // stable until the batch's tasks are done
  // The batch in one word: generation (32 bits), task count (16), next task (16). A task is
  // claimed by advancing it, so a helper that wakes late claims nothing of a finished batch,
  // and the caller waits for tasks, never for helpers that got none.
  std::atomic<uint64_t> ticket_{0};
  std::atomic<int> done_{0};  // tasks of the current batch finished
  uint32_t generation_ = 0;   // guarded by mu_
  std::atomic<bool> spinning_{false};
  unsigned burst_starts_ = 0;  // guarded by mu_; wakes sleeping helpers into a burst
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;  // guarded by mu_
  std::vector<std::thread> helpers_;
};

}  // namespace dronerl
