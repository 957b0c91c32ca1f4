// The size of one weights broadcast for a config: the actor's weights and the normaliser in
// one encoded envelope, as the learner publishes them to every subscriber each iteration.
#pragma once

#include "common/app/config.h"

namespace dronerl {

double WeightsBroadcastBytes(const Config& config);

}  // namespace dronerl
