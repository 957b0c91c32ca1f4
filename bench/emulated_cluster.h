// Machines emulated on one machine, for `dronerl bench cluster`: a network namespace per host
// and one for the learner, each joined to a switch (a bridge in a namespace of its own) by one
// veth link, shaped with tc's token bucket filter (tbf) at a given rate in both directions
// (tbf shapes egress only, so each link is shaped at the host's end and at the switch's). The
// learner has one link, as a machine has one NIC, and all its traffic crosses it.
//
// The calling process moves itself into the learner's namespace (so the learner it starts
// lives there, and its status queries stay on that namespace's loopback, off the counted
// link); Wrap() runs a program in a host's. Addresses come from RFC 2544's benchmarking range
// (198.18.0.0/15) and live only inside these namespaces. Needs root, `ip` and `tc`
// (iproute2); where they cannot run, available() is false and reason() says why.
// Not thread-safe; construct it before any thread or socket exists (setns moves one thread).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dronerl {

struct LinkCounters {
  int64_t rx_bytes = 0;  // into the learner
  int64_t tx_bytes = 0;  // out of the learner
};

class EmulatedCluster {
 public:
  EmulatedCluster(int hosts, double link_mbit);
  ~EmulatedCluster();  // deletes every namespace (and so the links)
  EmulatedCluster(const EmulatedCluster&) = delete;
  EmulatedCluster& operator=(const EmulatedCluster&) = delete;

  bool available() const { return available_; }
  const std::string& reason() const { return reason_; }

  static constexpr const char* kLearnerAddress = "198.18.80.1";
  // argv run inside host `host`'s namespace (0 <= host < hosts).
  std::vector<std::string> Wrap(int host, const std::vector<std::string>& argv) const;
  // The learner's link, as its kernel counts it (this process is in its namespace).
  LinkCounters LearnerLink() const;

 private:
  bool Run(const std::string& program, const std::string& arguments) const;
  std::string Namespace(const std::string& name) const { return prefix_ + name; }
  bool AddLink(const std::string& name, const std::string& address, double link_mbit);

  std::string prefix_;
  std::string ip_, tc_;  // the programs' paths (execv needs them)
  int hosts_ = 0;
  bool available_ = false;
  std::string reason_;
};

}  // namespace dronerl
