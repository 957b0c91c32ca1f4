// dronerl-relay: parses flags, runs a WeightsRelay until SIGINT/SIGTERM. One per host: the
// host's workers take their weights from it (dronerl-worker --weights-endpoint), so the
// learner's link carries one weights copy per host instead of one per worker.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/base/build_info.h"
#include "common/base/cli_table.h"
#include "common/base/guard_main.h"
#include "common/base/stop_signal.h"
#include "relay/weights_relay.h"

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"dronerl-relay: republishes a dronerl learner's weights to the workers of a host"};
  app.set_version_flag("--version", std::string(dronerl::BuildLine()),
                       "print the commit and build flags of this program, then exit");
  dronerl::WeightsRelayOptions options;
  int max_message_mb = 64;
  std::string endpoint_file;
  app.add_option("--learner-weights", options.upstream,
                 "the learner's weights endpoint tcp://HOST:PORT (its endpoints.json, or the "
                 "'weights' of its first output line)")
      ->required();
  app.add_option("--bind-host", options.bind_host, "where the workers reach the relay")
      ->capture_default_str();
  app.add_option("--port", options.port, "the relay's port (0: a free one, printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--max-message-mb", max_message_mb,
                 "the largest broadcast passed on (the learner's cluster.max_message_mb)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--endpoint-file", endpoint_file,
                 "writes the bound endpoint tcp://HOST:PORT to this file once listening");
  app.add_option("--server-public-key", options.upstream_keys.server_public_key_file,
                 "the learner's CURVE public key file (security on: with --secret-key)");
  app.add_option("--secret-key", options.upstream_keys.secret_key_file,
                 "the relay's CURVE secret key file; its public key must be on the learner's "
                 "allow-list");
  auto& down = options.downstream_security;
  app.add_option("--relay-secret-key", down.server_secret_key_file,
                 "the secret key the relay serves its workers with (security on: with "
                 "--relay-public-key and --allowed-keys)");
  app.add_option("--relay-public-key", down.server_public_key_file,
                 "its public key: the workers' --weights-server-public-key");
  app.add_option("--allowed-keys", down.allowed_keys_file,
                 "the workers' public keys, one per line (the learner's allow-list)");
  dronerl::AddCliTableFlag(app);
  CLI11_PARSE(app, argc, argv);
  options.max_message_bytes = static_cast<int64_t>(max_message_mb) << 20;
  down.enabled = !down.server_secret_key_file.empty() || !down.server_public_key_file.empty() ||
                 !down.allowed_keys_file.empty();
  const std::atomic<bool>& stop = dronerl::InstallStopSignals();
  try {
    if (down.enabled && (down.server_secret_key_file.empty() ||
                         down.server_public_key_file.empty() || down.allowed_keys_file.empty()))
      throw std::runtime_error(
          "--relay-secret-key, --relay-public-key and --allowed-keys go together");
    dronerl::WeightsRelay relay(options);
    std::cout << "relay weights " << relay.endpoint() << std::endl;
    if (!endpoint_file.empty()) {
      const std::string partial = endpoint_file + ".tmp";
      std::ofstream(partial) << relay.endpoint() << "\n";
      std::filesystem::rename(partial, endpoint_file);  // readers see it whole or not at all
    }
    return relay.Run(stop);
  } catch (const std::exception& e) {
    spdlog::error("relay failed: {}", e.what());
    return 1;
  }
}

}  // namespace

// CLI11's set-up can throw before Run's own handlers: nothing escapes main (guard_main.h).
int main(int argc, char** argv) {
  return dronerl::GuardMain([&] { return Run(argc, argv); },
                            [](const char* why) { spdlog::error("relay failed: {}", why); });
}
