// Reads VmRSS / VmHWM from /proc/PID/status.
#include "common/base/resident_memory.h"

#include <unistd.h>

#include <fstream>
#include <string>

namespace dronerl {
namespace {

int64_t StatusFieldKb(const std::string& file, const std::string& field) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field, 0) == 0) return std::stoll(line.substr(field.size()));
  return -1;
}

}  // namespace

int64_t SelfResidentKb() {
  return StatusFieldKb("/proc/self/status", "VmRSS:");
}

int64_t ResidentKbOf(pid_t pid) {
  return StatusFieldKb("/proc/" + std::to_string(pid) + "/status", "VmRSS:");
}

int64_t PeakResidentKbOf(pid_t pid) {
  return StatusFieldKb("/proc/" + std::to_string(pid) + "/status", "VmHWM:");
}

}  // namespace dronerl
