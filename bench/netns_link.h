// A link that can be cut: the chaos soak's way to sever one worker from the learner as a
// pulled cable would (packets vanish both ways; nobody gets a reset). Two network namespaces
// joined by one veth pair: "cluster" (198.18.78.1), where this process moves itself and so
// every process it starts, and "host" (198.18.78.2) for the worker behind the link. Addresses
// come from RFC 2544's benchmarking range and live only inside these namespaces; the machine's
// own namespace gets no address and no route. Needs root and `ip` (iproute2); where they are
// missing, available() is false and reason() says why.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

class NetnsLink {
 public:
  // Makes the namespaces and moves the calling process into "cluster". Call it before any
  // thread or socket exists: setns moves the calling thread only.
  NetnsLink();
  ~NetnsLink();  // deletes both namespaces (and so the link)
  NetnsLink(const NetnsLink&) = delete;
  NetnsLink& operator=(const NetnsLink&) = delete;

  bool available() const { return available_; }
  const std::string& reason() const { return reason_; }

  static constexpr const char* kClusterAddress = "198.18.78.1";
  // argv run inside the "host" namespace.
  std::vector<std::string> Wrap(const std::vector<std::string>& argv) const;
  void Cut();
  void Restore();

 private:
  bool Run(const std::string& command);
  std::string prefix_;
  std::string ip_;  // the ip program's path (execv needs one)
  bool available_ = false;
  std::string reason_;
};

}  // namespace dronerl
