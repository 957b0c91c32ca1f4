#include "common/base/idle_priority.h"

#include <pthread.h>
#include <sched.h>

namespace dronerl {

bool RunThisThreadAtIdlePriority() {
  sched_param param{};
  param.sched_priority = 0;  // the only priority SCHED_IDLE has
  return pthread_setschedparam(pthread_self(), SCHED_IDLE, &param) == 0;
}

}  // namespace dronerl
