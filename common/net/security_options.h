// Options of CURVE security: the learner's key pair and the allow-lists of worker keys and of
// client keys (the `security` config section), and the keys a worker or status client brings on its
// command line.
//
// With security on, the learner's control and weights sockets are CURVE servers: traffic is
// encrypted and a ZAP handler admits only public keys on the allow-list. Status is read-only;
// it is either served on loopback only without keys (allow_loopback_status, the default: log in
// to the learner's host, or tunnel) or, with allow_loopback_status: false, a CURVE server on the
// learner's bind_host that needs an allowed key like any worker.
#pragma once

#include <string>

#include "common/config/config_fields.h"

namespace dronerl {

struct SecurityOptions {
  bool enabled = false;                // off: plain TCP (warned about off loopback)
  std::string server_secret_key_file;  // the learner's secret key (from `dronerl keygen`)
  std::string server_public_key_file;  // its public key, checked to match; hand it to workers
  std::string allowed_keys_file;       // worker public keys, one per line (# comments)
  // Public keys of status and evaluation clients (`dronerl status`, `dronerl eval --learner`):
  // admitted on the control and status sockets only, never on weights, and never as a worker
  // (the learner drops their hello). Optional; a key on both lists is a worker.
  std::string client_keys_file;
  bool allow_loopback_status = true;  // serve status without keys, on 127.0.0.1 only

  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled);
    v.Field("server_secret_key_file", server_secret_key_file);
    v.Field("server_public_key_file", server_public_key_file);
    v.Field("allowed_keys_file", allowed_keys_file);
    v.Field("client_keys_file", client_keys_file);
    v.Field("allow_loopback_status", allow_loopback_status);
  }

  void Validate() const {
    if (!enabled) return;
    if (server_secret_key_file.empty())
      throw ConfigError("security.server_secret_key_file", "\"\"",
                        "is required when security.enabled is true (make one with dronerl keygen)");
    if (allowed_keys_file.empty())
      throw ConfigError("security.allowed_keys_file", "\"\"",
                        "is required when security.enabled is true (list worker public keys)");
  }
};

// What a CURVE client (a worker, `dronerl status`) needs: the learner's public key, to be sure
// it talks to the right learner, and its own secret key, whose public half must be on the
// learner's allow-list. Both empty = no security. Comes from command-line flags, not from the
// learner's config, because the client must authenticate before it receives that config.
struct CurveClientOptions {
  std::string server_public_key_file;
  std::string secret_key_file;

  bool enabled() const { return !server_public_key_file.empty() || !secret_key_file.empty(); }
};

}  // namespace dronerl
