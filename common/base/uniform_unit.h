// A uniform double in [0, 1) from 53 bits of a 64-bit generator: portable, unlike
// std::uniform_real_distribution, whose algorithm differs between standard libraries, so a
// seed gives the same episodes and actions with any of them.
#pragma once

#include <cstdint>
#include <random>

namespace dronerl {

inline double UniformUnit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// The same, scaled to [lo, hi): what the town and its moving obstacles draw from.
inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * UniformUnit(rng);
}

}  // namespace dronerl
