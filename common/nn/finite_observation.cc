// CheckFiniteObservations: one pass over the floats, the first bad one named.
#include "common/nn/finite_observation.h"

#include <cmath>
#include <string>

namespace dronerl {

Status CheckFiniteObservations(std::span<const float> obs, size_t row_width) {
  for (size_t i = 0; i < obs.size(); ++i) {
    if (std::isfinite(obs[i])) continue;
    const size_t width = row_width > 0 ? row_width : obs.size();
    return Status::InvalidArgument("observation row " + std::to_string(i / width) + ", float " +
                                   std::to_string(i % width) + " is " +
                                   (std::isnan(obs[i]) ? "nan"
                                    : obs[i] > 0       ? "inf"
                                                       : "-inf") +
                                   " (every observation float must be finite)");
  }
  return Status::Ok();
}

}  // namespace dronerl
