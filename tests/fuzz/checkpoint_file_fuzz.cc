// Checkpoint files: ReadCheckpointFile on any bytes verifies (format tag, hash) or says why not.
#include <cstddef>
#include <cstdint>

#include "common/rl/checkpoint.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dronerl::proto::Checkpoint checkpoint;
  (void)dronerl::ReadCheckpointFile(dronerl::fuzz::WriteInputFile(data, size), &checkpoint);
  return 0;
}
