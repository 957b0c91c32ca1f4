// The fixed order in which the A2C update adds its chunks' gradients: a pairwise tree over the
// chunk indices whose shape depends on the chunk count alone (never on threads or machines).
// Level by level, chunk i absorbs chunk i + s for s = 1, 2, 4, ... (i a multiple of 2s), so
// every aligned block of 2^k chunks [j 2^k, (j+1) 2^k) is one subtree: whoever holds such a
// block (a thread, or a learner shard on another machine) may sum it alone and hand on one
// partial, and the total has the same bits as summing everything in one place.
#pragma once

#include <cstddef>
#include <span>

namespace dronerl {

// Sums chunks[0..n) over elements [begin, end) into chunks[0] by the tree above (the others
// are scratch afterwards). Each element's sum is independent of the others, so any split of
// the elements over threads gives the same bits.
void TreeSumInPlace(std::span<float* const> chunks, size_t begin, size_t end);

}  // namespace dronerl
