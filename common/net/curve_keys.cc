// Z85 CURVE key pairs: generation through libzmq, key files and allow-lists.
#include "common/net/curve_keys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dronerl {
namespace {

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

// '#' is a Z85 digit, so a line is a comment only when it starts with '#' and is not a key.
bool IsComment(const std::string& trimmed) {
  return trimmed.empty() || (trimmed[0] == '#' && !IsZ85Key(trimmed));
}

// Writes `text` to a new file with `mode`; O_EXCL so an existing key is never overwritten.
void WriteNewFile(const std::string& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0)
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno) +
                             (errno == EEXIST ? " (keys are never overwritten)" : ""));
  ::fchmod(fd, mode);  // the umask must not widen nor narrow what we promise
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string err = std::strerror(errno);
      ::close(fd);
      throw std::runtime_error("cannot write " + path + ": " + err);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

}  // namespace

bool CurveAvailable() {
  return zmq_has("curve") != 0;
}

CurveKeyPair GenerateCurveKeyPair() {
  if (!CurveAvailable()) throw std::runtime_error("this libzmq has no CURVE support");
  char public_key[kZ85KeyLength + 1];
  char secret_key[kZ85KeyLength + 1];
  if (zmq_curve_keypair(public_key, secret_key) != 0)
    throw std::runtime_error(std::string("zmq_curve_keypair failed: ") + zmq_strerror(zmq_errno()));
  return {public_key, secret_key};
}

bool IsZ85Key(const std::string& key) {
  if (key.size() != kZ85KeyLength) return false;
  uint8_t bytes[32];
  return zmq_z85_decode(bytes, key.c_str()) != nullptr;
}

std::string CurvePublicKeyOf(const std::string& secret_key) {
  if (!IsZ85Key(secret_key)) throw std::runtime_error("not a Z85 CURVE key");
  char public_key[kZ85KeyLength + 1];
  if (zmq_curve_public(public_key, secret_key.c_str()) != 0)
    throw std::runtime_error(std::string("zmq_curve_public failed: ") + zmq_strerror(zmq_errno()));
  return public_key;
}

CurveKeyPair WriteCurveKeyPair(const std::string& dir, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos)
    throw std::runtime_error("key name '" + name + "' must be non-empty and contain no '/'");
  std::filesystem::create_directories(dir);
  const CurveKeyPair keys = GenerateCurveKeyPair();
  const std::string base = (std::filesystem::path(dir) / name).string();
  WriteNewFile(base + ".secret",
               "# dronerl CURVE secret key '" + name + "': keep it private (mode 0600)\n" +
                   keys.secret_key + "\n",
               0600);
  WriteNewFile(base + ".public",
               "# dronerl CURVE public key '" + name + "': give it to the learner's allow-list\n" +
                   keys.public_key + "\n",
               0644);
  return keys;
}

std::string ReadCurveKeyFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read key file " + path);
  std::string line, key;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line = Trim(line);
    if (IsComment(line)) continue;
    if (!key.empty())
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": more than one key in a key file");
    if (!IsZ85Key(line))
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": not a 40-character Z85 CURVE key");
    key = line;
  }
  if (key.empty()) throw std::runtime_error(path + ": no key in the file");
  return key;
}

bool SecretKeyModeIsPrivate(const struct stat& st) {
  const unsigned mode = st.st_mode & 0777;
  if ((mode & 0077) == 0) return true;
  // Kubernetes' Secret volumes with an fsGroup: root owns the file, the pod's group may read
  // it (0440), and the pod runs as a non-root member of that group. Group-read is then how
  // this process reads its own key, as PostgreSQL accepts for a root-owned key (0640).
  if (st.st_uid != 0 || ::geteuid() == 0 || (mode & 0037) != 0) return false;
  if (st.st_gid == ::getegid()) return true;
  std::vector<gid_t> groups(static_cast<size_t>(std::max(0, ::getgroups(0, nullptr))));
  const int n = ::getgroups(static_cast<int>(groups.size()), groups.data());
  return std::find(groups.begin(), groups.begin() + std::max(0, n), st.st_gid) !=
         groups.begin() + std::max(0, n);
}

CurveKeyPair ReadCurveSecretKeyFile(const std::string& path) {
  // Refused, not warned about: a secret that others can read is a key anyone may already hold.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !SecretKeyModeIsPrivate(st)) {
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(st.st_mode & 0777));
    throw std::runtime_error("secret key file " + path +
                             " is readable or writable by group or others (mode " + mode +
                             "); chmod 600 it");
  }
  const std::string secret = ReadCurveKeyFile(path);
  return {CurvePublicKeyOf(secret), secret};
}

std::set<std::string> ReadAllowedKeys(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read allow-list " + path);
  std::set<std::string> keys;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream fields(line);
    std::string key;
    if (!(fields >> key) || IsComment(key)) continue;  // what follows a key is its name
    if (!IsZ85Key(key))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": '" + key +
                               "' is not a 40-character Z85 CURVE public key");
    keys.insert(key);
  }
  return keys;
}

}  // namespace dronerl
