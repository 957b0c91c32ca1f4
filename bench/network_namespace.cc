// FindSystemProgram: access(2) over the usual folders; EnterNetworkNamespace: setns(2) on the
// namespace's mount under /run/netns.
#include "bench/network_namespace.h"

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

namespace dronerl {

std::string FindSystemProgram(const std::string& name) {
  for (const char* dir : {"/usr/sbin/", "/sbin/", "/usr/bin/", "/bin/"}) {
    std::string path = dir + name;
    if (::access(path.c_str(), X_OK) == 0) return path;
  }
  return "";
}

bool EnterNetworkNamespace(const std::string& name) {
  const int fd = ::open(("/run/netns/" + name).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool entered = ::setns(fd, CLONE_NEWNET) == 0;
  ::close(fd);
  return entered;
}

}  // namespace dronerl
