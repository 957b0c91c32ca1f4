// Checkpoint files of a run: one protobuf file each (proto::CheckpointFile wrapping a
// proto::Checkpoint with a format tag and a hash), written atomically (temporary file, fsync,
// rename, fsync of the directory) so a crash leaves the old file or the new one, never half
// of one. The last K are kept; loading walks from the newest to the first that verifies.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "checkpoint.pb.h"
#include "common/base/status.h"

namespace dronerl {

inline constexpr const char* kCheckpointFormat = "dronerl.checkpoint.v1";

class CheckpointStore {
 public:
  // `dir` is created when missing. keep >= 1.
  CheckpointStore(std::filesystem::path dir, int keep);

  const std::filesystem::path& dir() const { return dir_; }

  // Writes checkpoint-<iteration>.pb atomically, then deletes all but the newest `keep` of
  // this run's series (the files this store wrote, and those adopted by AdoptSeries): a file
  // another run left in the directory is never deleted.
  // Refuses (std::invalid_argument) weights that are not all finite; throws
  // std::runtime_error on an I/O failure (the previous checkpoints are untouched).
  std::filesystem::path Write(const proto::Checkpoint& checkpoint, int64_t iteration);

  // Writes `filename` (e.g. "best.pb") in the directory atomically, outside the kept series.
  std::filesystem::path WriteAs(const proto::Checkpoint& checkpoint, const std::string& filename);

  // A resumed run's series: the files up to `up_to_iteration` (the checkpoint it resumed
  // from) join the files this store may prune.
  void AdoptSeries(int64_t up_to_iteration);

  // Checkpoint files, newest (highest iteration) first.
  std::vector<std::filesystem::path> List() const;

  // The newest file that reads, verifies and passes `accept` (which returns Ok or why it
  // refuses, e.g. another architecture; null accepts all). Each refused file is logged with its
  // reason. nullopt when none qualifies.
  std::optional<std::filesystem::path> LoadNewest(
      const std::function<Status(const proto::Checkpoint&)>& accept, proto::Checkpoint* out) const;

 private:
  std::filesystem::path dir_;
  int keep_;
  std::vector<std::filesystem::path> owned_;  // this run's series
};

// Reads and verifies one checkpoint file: Ok and `out` filled, or why not (NotFound "cannot
// open", Corruption "truncated or corrupt: hash mismatch", "not a dronerl checkpoint", ...).
Status ReadCheckpointFile(const std::filesystem::path& path, proto::Checkpoint* out);

// Writes `bytes` to `path` atomically (temporary file in the same directory, created with
// O_EXCL | O_NOFOLLOW, fsync, rename, fsync of the directory). Throws std::runtime_error naming
// the path on failure, and when `path` is a symbolic link (never followed or replaced).
void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

}  // namespace dronerl
