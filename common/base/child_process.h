// A child process owned by an object: started with fork+exec, signalled and reaped by the
// owner, and killed (SIGKILL) and reaped when the owner is destroyed, so no test, launcher or
// benchmark ever leaves a process behind. The child also gets SIGKILL if its parent dies.
// Not thread-safe; one owner.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace dronerl {

class ChildProcess {
 public:
  ChildProcess() = default;
  // Starts argv[0] (a path) with the arguments; stdout and stderr go to `log_path` when it
  // is not empty (appended), else they are inherited. Throws std::runtime_error when the
  // program cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path = "");
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();           // false once it has exited (and been reaped)
  void Signal(int signal);  // no-op once it has exited

  // Waits up to `timeout_ms` (< 0: forever) for it to exit; returns its exit code (128 + n
  // when killed by signal n), or nullopt when it is still running.
  std::optional<int> Wait(int timeout_ms);

  // SIGTERM, up to `grace_ms` to exit, then SIGKILL; returns the exit code.
  int Stop(int grace_ms);

 private:
  void Reap(int status);
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace dronerl
