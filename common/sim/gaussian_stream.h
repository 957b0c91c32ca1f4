// Standard normal numbers from a seeded stream of our own (SplitMix64 -> Box-Muller), so a seed
// gives the same sequence on every platform and standard library; 8 bytes of state, cheap to
// reseed at every Reset. The range sensors' noise and the wind's gusts each own one.
#pragma once

#include <cmath>
#include <cstdint>

#include "common/base/split_mix64.h"

namespace dronerl {

class GaussianStream {
 public:
  // Restarts the stream: the same seed gives the same sequence.
  void Seed(uint64_t seed) {
    bits_ = SplitMix64(seed);
    has_spare_ = false;
  }

  // The next standard normal number.
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(NextUniform()));
    const double angle = 2.0 * 3.14159265358979323846 * NextUniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  double NextUniform() {  // SplitMix64 -> (0, 1]
    const uint64_t z = bits_.Next();
    return (static_cast<double>(z >> 11) + 1.0) * 0x1.0p-53;
  }

  SplitMix64 bits_;
  double spare_ = 0;  // Box-Muller makes two normals per draw
  bool has_spare_ = false;
};

}  // namespace dronerl
