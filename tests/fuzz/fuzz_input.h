// What the fuzz targets share: the input as text, split into parts at NUL bytes, and a file
// holding bytes for the decoders that read files (checkpoints, allow-lists).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace dronerl::fuzz {

// The input split at each NUL byte (so one input can carry a YAML text and its --set lines).
inline std::vector<std::string> SplitAtNul(const uint8_t* data, size_t size) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      parts.emplace_back();
    } else {
      parts.back() += static_cast<char>(data[i]);
    }
  }
  return parts;
}

// A file of this process under /dev/shm (memory, so an iteration costs microseconds), rewritten
// with each input.
inline const std::string& WriteInputFile(const uint8_t* data, size_t size) {
  static const std::string path = "/dev/shm/dronerl-fuzz-" + std::to_string(::getpid());
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace dronerl::fuzz
