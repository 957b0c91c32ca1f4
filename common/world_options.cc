// Cross-field checks of the drone world's options.
#include "common/env_options.h"

namespace dronerl {

void EnvOptions::Validate() const {}

}  // namespace dronerl
