// CheckpointStore: atomic protobuf checkpoint files with a verifying hash.
#include "common/rl/checkpoint.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dronerl {
namespace fs = std::filesystem;
namespace {

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

[[noreturn]] void Fail(const std::string& what, const fs::path& path) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
}

// The iteration encoded in "checkpoint-<n>.pb", or -1.
int64_t IterationOf(const fs::path& p) {
  const std::string name = p.filename().string();
  const std::string prefix = "checkpoint-", suffix = ".pb";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.substr(name.size() - suffix.size()) != suffix)
    return -1;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return -1;
  return std::stoll(digits);
}

}  // namespace

void WriteFileAtomically(const fs::path& path, const std::string& bytes) {
  // A name of its own per write (pid and a process-wide count), so two writers of one path,
  // in one process or two, never share or remove each other's temporary file.
  static std::atomic<uint64_t> writes{0};
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." +
                       std::to_string(writes.fetch_add(1));
  // O_EXCL | O_NOFOLLOW: a file or link planted at the temporary's name is refused, never
  // written through.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) Fail("cannot create", tmp);
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      ::unlink(tmp.c_str());
      Fail("cannot write", tmp);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail("cannot fsync", tmp);
  }
  ::close(fd);
  // rename() replaces a link without following it, so the file a planted link points to is
  // safe either way; refusing says that someone planted one, where replacing it would hide it.
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("refusing to replace " + path.string() +
                             ": it is a symbolic link (not followed; remove it)");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    Fail("cannot rename into", path);
  }
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const int dir_fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {  // makes the rename itself durable
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

CheckpointStore::CheckpointStore(fs::path dir, int keep) : dir_(std::move(dir)), keep_(keep) {
  if (keep < 1) throw std::invalid_argument("keep_checkpoints must be >= 1");
  fs::create_directories(dir_);
}

fs::path CheckpointStore::WriteAs(const proto::Checkpoint& checkpoint,
                                  const std::string& filename) {
  for (float p : checkpoint.weights().params())
    if (!std::isfinite(p)) throw std::invalid_argument("refusing to save non-finite weights");
  proto::CheckpointFile file;
  file.set_format(kCheckpointFormat);
  if (!checkpoint.SerializeToString(file.mutable_payload()))
    throw std::runtime_error("cannot serialize the checkpoint");
  file.set_payload_fnv1a64(Fnv1a64(file.payload()));
  fs::path path = dir_ / filename;
  WriteFileAtomically(path, file.SerializeAsString());
  return path;
}

fs::path CheckpointStore::Write(const proto::Checkpoint& checkpoint, int64_t iteration) {
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint-%012lld.pb", static_cast<long long>(iteration));
  fs::path path = WriteAs(checkpoint, name);
  // Prune only this run's series: the files this store wrote or adopted, never a file some
  // other run left beside them (whatever its iteration).
  owned_.erase(std::remove(owned_.begin(), owned_.end(), path), owned_.end());
  owned_.push_back(path);
  std::sort(owned_.begin(), owned_.end(),
            [](const fs::path& a, const fs::path& b) { return IterationOf(a) > IterationOf(b); });
  while (owned_.size() > static_cast<size_t>(keep_)) {
    std::error_code ec;
    if (owned_.back() != path) fs::remove(owned_.back(), ec);
    owned_.pop_back();
  }
  return path;
}

void CheckpointStore::AdoptSeries(int64_t up_to_iteration) {
  for (const fs::path& p : List())
    if (IterationOf(p) <= up_to_iteration &&
        std::find(owned_.begin(), owned_.end(), p) == owned_.end())
      owned_.push_back(p);
}

std::vector<fs::path> CheckpointStore::List() const {
  std::vector<std::pair<int64_t, fs::path>> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const int64_t it = IterationOf(entry.path());
    if (it >= 0 && entry.is_regular_file()) found.emplace_back(it, entry.path());
  }
  std::sort(found.begin(), found.end(), [](auto& a, auto& b) { return a.first > b.first; });
  std::vector<fs::path> paths;
  paths.reserve(found.size());
  for (auto& [it, p] : found) paths.push_back(p);
  return paths;
}

Status ReadCheckpointFile(const fs::path& path, proto::Checkpoint* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("cannot open");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  proto::CheckpointFile file;
  if (!file.ParseFromString(buffer.str()))
    return Status::Corruption("truncated or corrupt: not a protobuf file");
  if (file.format() != kCheckpointFormat)
    return Status::Corruption("not a dronerl checkpoint (format '" + file.format() + "')");
  if (Fnv1a64(file.payload()) != file.payload_fnv1a64())
    return Status::Corruption("truncated or corrupt: hash mismatch");
  proto::Checkpoint checkpoint;
  if (!checkpoint.ParseFromString(file.payload())) return Status::Corruption("corrupt payload");
  *out = std::move(checkpoint);
  return Status::Ok();
}

std::optional<fs::path> CheckpointStore::LoadNewest(
    const std::function<Status(const proto::Checkpoint&)>& accept, proto::Checkpoint* out) const {
  for (const fs::path& path : List()) {
    proto::Checkpoint candidate;
    Status status = ReadCheckpointFile(path, &candidate);
    if (status.ok() && accept) status = accept(candidate);
    if (status.ok()) {
      *out = std::move(candidate);
      return path;
    }
    spdlog::warn("checkpoint {} refused: {}; trying an older one", path.string(), status.message());
  }
  return std::nullopt;
}

}  // namespace dronerl
