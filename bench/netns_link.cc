// NetnsLink: `ip` makes the namespaces and the veth pair; setns(2) moves this process.
#include "bench/netns_link.h"

#include <unistd.h>

#include <cstdlib>

#include "bench/network_namespace.h"

namespace dronerl {

NetnsLink::NetnsLink() : prefix_("drlchaos" + std::to_string(::getpid())) {
  if (::geteuid() != 0) {
    reason_ = "network namespaces need root";
    return;
  }
  ip_ = FindSystemProgram("ip");
  if (ip_.empty()) {
    reason_ = "no ip (iproute2); deploy/install-deps.sh installs it";
    return;
  }
  const std::string cluster = prefix_ + "c", host = prefix_ + "h";
  const bool made =
      Run("ip netns add " + cluster) && Run("ip netns add " + host) &&
      Run("ip -n " + cluster + " link set lo up") && Run("ip -n " + host + " link set lo up") &&
      Run("ip -n " + cluster + " link add eth0 type veth peer name eth0 netns " + host) &&
      Run("ip -n " + cluster + " addr add " + kClusterAddress + "/30 dev eth0") &&
      Run("ip -n " + host + " addr add 198.18.78.2/30 dev eth0") &&
      Run("ip -n " + cluster + " link set eth0 up") && Run("ip -n " + host + " link set eth0 up");
  if (!made) {
    reason_ = "this machine cannot make network namespaces or veth pairs (ip netns/link failed)";
    return;
  }
  if (!EnterNetworkNamespace(cluster)) {
    reason_ = "setns into the cluster's namespace failed";
    return;
  }
  available_ = true;
}

NetnsLink::~NetnsLink() {
  (void)Run("ip netns del " + prefix_ + "h");
  (void)Run("ip netns del " + prefix_ + "c");
}

// `command` starts with "ip ".
bool NetnsLink::Run(const std::string& command) {
  if (ip_.empty()) return false;
  return std::system((ip_ + command.substr(2) + " > /dev/null 2>&1").c_str()) == 0;
}

std::vector<std::string> NetnsLink::Wrap(const std::vector<std::string>& argv) const {
  std::vector<std::string> wrapped = {ip_, "netns", "exec", prefix_ + "h"};
  wrapped.insert(wrapped.end(), argv.begin(), argv.end());
  return wrapped;
}

// Down on the cluster's side: the host side's carrier goes too, so nothing passes either way.
void NetnsLink::Cut() {
  (void)Run("ip -n " + prefix_ + "c link set eth0 down");
}
void NetnsLink::Restore() {
  (void)Run("ip -n " + prefix_ + "c link set eth0 up");
}

}  // namespace dronerl
