// The town as JSON (`dronerl town --json`, and the scene `dronerl replay` draws): its figures
// (obstacles by kind, straight-line blocking, tall buildings, route lengths), its obstacles,
// moving obstacles, zones and limits.
#pragma once

#include "common/base/json.h"
#include "common/sim/world.h"

namespace dronerl {

Json TownJson(const World& world);

// [x, y, z] to 3 decimals.
Json Vec3Json(const Eigen::Vector3d& v);

}  // namespace dronerl
