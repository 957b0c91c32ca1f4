// ReadRunFileChunk: pread(2) from the offset, then cut back to the last whole line.
#include "learner/run_file_chunk.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace dronerl {

Status ReadRunFileChunk(const std::string& path, int64_t offset, size_t max_bytes,
                        RunFileChunk* out) {
  *out = RunFileChunk{};
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) return Status::NotFound(path + " does not exist yet");
    return Status::IoError("cannot read " + path + ": " + std::strerror(error));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::IoError("cannot read " + path + ": not a regular file");
  }
  out->file_size = st.st_size;
  if (offset < 0) offset = 0;
  if (offset >= st.st_size) {
    ::close(fd);
    out->next_offset = st.st_size;
    return Status::Ok();
  }
  const auto wanted =
      static_cast<size_t>(std::min<int64_t>(static_cast<int64_t>(max_bytes), st.st_size - offset));
  out->text.resize(wanted);
  size_t got = 0;
  while (got < wanted) {
    const ssize_t n = ::pread(fd, out->text.data() + got, wanted - got,
                              static_cast<off_t>(offset + static_cast<int64_t>(got)));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      out->text.clear();
      return Status::IoError("cannot read " + path + ": " + std::strerror(error));
    }
    if (n == 0) break;  // truncated while read
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  out->text.resize(got);
  const size_t last_newline = out->text.rfind('\n');
  if (last_newline != std::string::npos) {
    out->text.resize(last_newline + 1);
  } else if (got < max_bytes) {
    out->text.clear();  // only a row still being written
  }  // else: one line longer than max_bytes, returned cut so that reading moves on
  out->next_offset = offset + static_cast<int64_t>(out->text.size());
  return Status::Ok();
}

}  // namespace dronerl
