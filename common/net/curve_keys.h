// CURVE key pairs as Z85 text: generated with libzmq, written by `dronerl keygen` (the secret
// file mode 0600), read back by the learner, workers and clients, and allow-lists of public keys.
//
// File format, one key per file: comment lines starting with '#', then the 40-character Z85
// key on its own line. An allow-list holds one public key per line, optionally followed by
// whitespace and a name; lines starting with '#' are comments ('#' is also a Z85 digit, so a
// 40-character key line is always a key). Every reader throws std::runtime_error naming the file
// and the line on bad input; these are start-up errors, caught in main() and printed as one line.
#pragma once

#include <sys/stat.h>

#include <set>
#include <string>

namespace dronerl {

inline constexpr size_t kZ85KeyLength = 40;  // 32 bytes in Z85

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters
};

// True when this libzmq was built with CURVE (Debian's is).
bool CurveAvailable();

// A fresh key pair from libzmq's random source. Throws if CURVE is unavailable.
CurveKeyPair GenerateCurveKeyPair();

// The public half of a Z85 secret key. Throws on a malformed key.
std::string CurvePublicKeyOf(const std::string& secret_key);

// True for 40 characters of the Z85 alphabet that decode to 32 bytes.
bool IsZ85Key(const std::string& key);

// Writes DIR/NAME.public (mode 0644) and DIR/NAME.secret (mode 0600, created with that mode so
// the secret is never readable by others, not even briefly). Refuses to overwrite an existing
// file. Returns the key pair written.
CurveKeyPair WriteCurveKeyPair(const std::string& dir, const std::string& name);

// Reads one key (public or secret) from a key file.
std::string ReadCurveKeyFile(const std::string& path);

// Whether a secret key file's owner and mode keep it private: no bit of 0077, or (Kubernetes'
// Secret volume with an fsGroup) owned by root, group-readable only (0440, 0640), and read by
// a non-root process in that group.
bool SecretKeyModeIsPrivate(const struct stat& st);

// Reads a secret key file and derives its public key. Throws std::runtime_error when
// SecretKeyModeIsPrivate says no: chmod 600 it.
CurveKeyPair ReadCurveSecretKeyFile(const std::string& path);

// The public keys of an allow-list file.
std::set<std::string> ReadAllowedKeys(const std::string& path);

}  // namespace dronerl
