// TreeSumInPlace: the strided pairwise tree, one element range at a time.
#include "common/rl/chunk_sum.h"

namespace dronerl {

void TreeSumInPlace(std::span<float* const> chunks, size_t begin, size_t end) {
  const size_t n = chunks.size();
  for (size_t stride = 1; stride < n; stride *= 2)
    for (size_t i = 0; i + stride < n; i += 2 * stride) {
      float* into = chunks[i];
      const float* from = chunks[i + stride];
      for (size_t k = begin; k < end; ++k) into[k] += from[k];
    }
}

}  // namespace dronerl
