// SplitMix64 (Steele, Lea and Flood, 2014): a 64-bit counter stepped by the golden gamma and
// passed through a finaliser. Every seeded stream of our own uses this one definition (episode
// seeds, town choice, sensor noise tags, Gaussian noise), so a seed gives the same numbers on
// every platform and standard library. 8 bytes of state, free to copy and reseed.
#pragma once

#include <cstdint>

namespace dronerl {

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(uint64_t state = 0) : state_(state) {}

  // Advances the counter and returns the next 64-bit value of the stream.
  constexpr uint64_t Next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  // The first value of the stream seeded with `seed`: a hash that spreads nearby seeds over
  // unrelated 64-bit values.
  static constexpr uint64_t Hash(uint64_t seed) { return SplitMix64(seed).Next(); }

 private:
  uint64_t state_;
};

}  // namespace dronerl
