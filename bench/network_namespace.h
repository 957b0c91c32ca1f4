// What the namespace-building benchmarks (bench/netns_link.h, bench/emulated_cluster.h)
// share: finding iproute2's programs, and moving this process into a named namespace.
#pragma once

#include <string>

namespace dronerl {

// The path of a system program (`ip`, `tc`) in the usual sbin/bin folders, or "".
std::string FindSystemProgram(const std::string& name);

// Moves the calling thread (before any other thread exists: the process) into the network
// namespace `ip netns add NAME` made. False when it cannot.
bool EnterNetworkNamespace(const std::string& name);

}  // namespace dronerl
