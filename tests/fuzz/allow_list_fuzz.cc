// The CURVE allow-list (security.allowed_keys_file, security.client_keys_file): any bytes give
// a set of valid Z85 keys or a runtime_error naming the file and line.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "common/net/curve_keys.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    for (const std::string& key :
         dronerl::ReadAllowedKeys(dronerl::fuzz::WriteInputFile(data, size)))
      if (!dronerl::IsZ85Key(key)) __builtin_trap();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
