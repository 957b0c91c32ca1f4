// EmulatedCluster: `ip` makes the namespaces, the bridge and the veth links, `tc` shapes them,
// setns(2) moves this process into the learner's namespace, /proc/self/net/dev counts.
#include "bench/emulated_cluster.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/network_namespace.h"

namespace dronerl {
namespace {

// Namespaces an earlier bench left behind when it was killed (no destructor ran): named
// "drlc" + its pid + a role, and that pid is gone.
void RemoveStaleNamespaces(const std::string& ip) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/run/netns", error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("drlc", 0) != 0) continue;
    const std::string pid = name.substr(4, name.find_first_not_of("0123456789", 4) - 4);
    if (pid.empty() || std::filesystem::exists("/proc/" + pid)) continue;
    std::string command = ip;
    command.append(" netns del ").append(name).append(" > /dev/null 2>&1");
    (void)std::system(command.c_str());
  }
}

std::string HostAddress(int host) {
  return "198.18.80." + std::to_string(10 + host);
}

}  // namespace

EmulatedCluster::EmulatedCluster(int hosts, double link_mbit)
    : prefix_("drlc" + std::to_string(::getpid())), hosts_(hosts) {
  if (::geteuid() != 0) {
    reason_ = "network namespaces need root";
    return;
  }
  ip_ = FindSystemProgram("ip");
  tc_ = FindSystemProgram("tc");
  if (ip_.empty() || tc_.empty()) {
    reason_ = "no ip or tc (iproute2); deploy/install-deps.sh installs it";
    return;
  }
  RemoveStaleNamespaces(ip_);
  const std::string sw = Namespace("sw");
  if (!Run(ip_, "netns add " + sw) || !Run(ip_, "-n " + sw + " link add br0 type bridge") ||
      !Run(ip_, "-n " + sw + " link set br0 up")) {
    reason_ = "this machine cannot make network namespaces or bridges (ip netns/link failed)";
    return;
  }
  if (!AddLink("l", std::string(kLearnerAddress), link_mbit)) return;
  for (int h = 0; h < hosts; ++h)
    if (!AddLink("h" + std::to_string(h), HostAddress(h), link_mbit)) return;
  if (!EnterNetworkNamespace(Namespace("l"))) {
    reason_ = "setns into the learner's namespace failed";
    return;
  }
  available_ = true;
}

// Namespace `name` with eth0 at `address`, its peer port-NAME on the switch's bridge, and a
// tbf at `link_mbit` on both ends. The bucket holds 1 ms at the rate, and at least 64 KiB so
// that a segmentation-offloaded packet passes whole; up to 100 ms may queue behind it.
bool EmulatedCluster::AddLink(const std::string& name, const std::string& address,
                              double link_mbit) {
  const std::string ns = Namespace(name), sw = Namespace("sw"), port = "port-" + name;
  const int64_t burst = std::max<int64_t>(64 * 1024, static_cast<int64_t>(link_mbit * 125));
  std::ostringstream tbf;
  tbf << "root tbf rate " << link_mbit << "mbit burst " << burst << " latency 100ms";
  const bool linked =
      Run(ip_, "netns add " + ns) && Run(ip_, "-n " + ns + " link set lo up") &&
      Run(ip_, "-n " + sw + " link add " + port + " type veth peer name eth0 netns " + ns) &&
      Run(ip_, "-n " + sw + " link set " + port + " master br0 up") &&
      Run(ip_, "-n " + ns + " addr add " + address + "/24 dev eth0") &&
      Run(ip_, "-n " + ns + " link set eth0 up");
  if (!linked) {
    reason_ = "this machine cannot make veth pairs between namespaces (ip link failed)";
    return false;
  }
  if (!Run(tc_, "-n " + ns + " qdisc add dev eth0 " + tbf.str()) ||
      !Run(tc_, "-n " + sw + " qdisc add dev " + port + " " + tbf.str())) {
    reason_ = "tc cannot add a tbf qdisc on this machine (sch_tbf missing?)";
    return false;
  }
  return true;
}

EmulatedCluster::~EmulatedCluster() {
  if (ip_.empty()) return;
  for (int h = 0; h < hosts_; ++h)
    (void)Run(ip_, "netns del " + Namespace("h" + std::to_string(h)));
  (void)Run(ip_, "netns del " + Namespace("l"));
  (void)Run(ip_, "netns del " + Namespace("sw"));
}

bool EmulatedCluster::Run(const std::string& program, const std::string& arguments) const {
  return std::system((program + " " + arguments + " > /dev/null 2>&1").c_str()) == 0;
}

std::vector<std::string> EmulatedCluster::Wrap(int host,
                                               const std::vector<std::string>& argv) const {
  std::vector<std::string> wrapped = {ip_, "netns", "exec", Namespace("h" + std::to_string(host))};
  wrapped.insert(wrapped.end(), argv.begin(), argv.end());
  return wrapped;
}

// /proc/self/net/dev lists the calling thread's namespace: "eth0: rx_bytes ... (8 rx fields)
// tx_bytes ...".
LinkCounters EmulatedCluster::LearnerLink() const {
  std::ifstream dev("/proc/self/net/dev");
  std::string line;
  LinkCounters counters;
  while (std::getline(dev, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    if (name != "eth0") continue;
    std::istringstream fields(line.substr(colon + 1));
    int64_t skip = 0;
    fields >> counters.rx_bytes;
    for (int i = 0; i < 7; ++i) fields >> skip;
    fields >> counters.tx_bytes;
  }
  return counters;
}

}  // namespace dronerl
