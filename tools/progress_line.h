// Progress of long work on stderr (`dronerl eval`): "eval policy: 340/1000 routes, 56 routes/s,
// ETA 12 s". On a terminal one line rewritten in place (at most 5 times a second); into a file
// or a pipe one line at every tenth of the way, so logs stay short.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace dronerl {

class ProgressLine {
 public:
  // `what` opens the line, `unit` names what is counted ("routes"). `out` defaults to stderr;
  // `terminal` to whether `out` is one.
  ProgressLine(std::string what, std::string unit, long long total, std::FILE* out = stderr);
  ProgressLine(std::string what, std::string unit, long long total, std::FILE* out, bool terminal);

  // `done` of `total` so far (any thread, one at a time).
  void Update(long long done);
  // The last line (done == total or wherever it stopped), ended by a newline on a terminal.
  void Finish();

  // "340/1000 routes, 56.0 routes/s, ETA 12 s" for `done` after `elapsed_s`.
  static std::string Text(long long done, long long total, const std::string& unit,
                          double elapsed_s);

 private:
  void Print(long long done, bool final);

  std::string what_, unit_;
  long long total_;
  std::FILE* out_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  double last_print_s_ = -1.0;
  int last_decile_ = 0;
  long long last_done_ = 0;
};

}  // namespace dronerl
