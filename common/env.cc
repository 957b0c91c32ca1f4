#include "common/env.h"

namespace dronerl {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning:
      return "running";
    case Outcome::kReached:
      return "reached";
    case Outcome::kCrashObstacle:
      return "crash_obstacle";
    case Outcome::kCrashFloor:
      return "crash_floor";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kOutOfBounds:
      return "out_of_bounds";
  }
  return "unknown";
}

}  // namespace dronerl
