// A bounded read of a file the learner writes in its run directory (metrics.csv,
// config.yaml), for the dashboard's HTTP routes: whole lines from a byte offset, at most a
// given number of bytes, so a long run's metrics.csv is fetched in pieces and a response never
// holds more than that. No sockets, no state: each call opens, reads and closes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/base/status.h"

namespace dronerl {

struct RunFileChunk {
  std::string text;         // whole lines (each ending in '\n') from `offset`
  int64_t next_offset = 0;  // the byte after `text`: where the next read starts
  int64_t file_size = 0;    // the file's size when it was read
};

// Reads whole lines of `path` from byte `offset`, at most `max_bytes` of them (a single line
// longer than that is returned cut at max_bytes, so a read always moves on). A trailing line
// without its '\n' (a row being written) is left for the next read. An offset past the end
// gives no text and next_offset = the file's size. The file is opened with O_NOFOLLOW (the
// run directory's rule: no file in it is read or written through a link).
// Errors: NotFound when the file does not exist (yet), IoError on anything else.
[[nodiscard]] Status ReadRunFileChunk(const std::string& path, int64_t offset, size_t max_bytes,
                                      RunFileChunk* out);

}  // namespace dronerl
