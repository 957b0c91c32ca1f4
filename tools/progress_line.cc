// ProgressLine: rate over the whole run so far; ETA = what is left at that rate.
#include "tools/progress_line.h"

#include <unistd.h>

#include <cmath>

namespace dronerl {

ProgressLine::ProgressLine(std::string what, std::string unit, long long total, std::FILE* out)
    : ProgressLine(std::move(what), std::move(unit), total, out, isatty(fileno(out)) == 1) {}

ProgressLine::ProgressLine(std::string what, std::string unit, long long total, std::FILE* out,
                           bool terminal)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      terminal_(terminal),
      start_(std::chrono::steady_clock::now()) {}

std::string ProgressLine::Text(long long done, long long total, const std::string& unit,
                               double elapsed_s) {
  const double rate = elapsed_s > 0 ? done / elapsed_s : 0.0;
  char buf[160];
  if (done >= total) {
    std::snprintf(buf, sizeof buf, "%lld/%lld %s, %.1f %s/s, done in %.1f s", done, total,
                  unit.c_str(), rate, unit.c_str(), elapsed_s);
  } else if (rate > 0) {
    std::snprintf(buf, sizeof buf, "%lld/%lld %s, %.1f %s/s, ETA %.0f s", done, total, unit.c_str(),
                  rate, unit.c_str(), std::ceil((total - done) / rate));
  } else {
    std::snprintf(buf, sizeof buf, "%lld/%lld %s, ETA unknown", done, total, unit.c_str());
  }
  return buf;
}

void ProgressLine::Print(long long done, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string text = what_ + ": " + Text(done, total_, unit_, elapsed);
  if (terminal_) {
    std::fprintf(out_, "\r\033[K%s%s", text.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
  last_print_s_ = elapsed;
}

void ProgressLine::Update(long long done) {
  last_done_ = done;
  if (total_ <= 0) return;
  if (terminal_) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (last_print_s_ < 0 || elapsed - last_print_s_ >= 0.2) Print(done, false);
    return;
  }
  const int decile = static_cast<int>(10 * done / total_);
  if (decile > last_decile_ && done < total_) {
    last_decile_ = decile;
    Print(done, false);
  }
}

void ProgressLine::Finish() {
  Print(last_done_, true);
}

}  // namespace dronerl
