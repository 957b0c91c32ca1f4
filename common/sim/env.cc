#include "common/sim/env.h"

namespace dronerl {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning:
      return "running";
    case Outcome::kSuccess:
      return "success";
    case Outcome::kCollision:
      return "collision";
    case Outcome::kGroundContact:
      return "ground_contact";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kOutOfBounds:
      return "out_of_bounds";
    case Outcome::kFailure:
      return "failure";
    case Outcome::kDroneContact:
      return "drone_contact";
  }
  return "unknown";
}

}  // namespace dronerl
