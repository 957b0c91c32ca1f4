// Peer-supplied text at a real learner process: a hello whose host holds a newline and a
// forged log line stays inside the learner's one "worker N joined" line, escaped. Before, the
// host went into the log as it came, and the forged line stood in the log as the learner's own.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "tests/system/dist_harness.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::LocalCluster;
using testing::RawPeer;
using testing::TempDir;
using testing::WaitFor;

TEST(PeerText, ANewlineInHelloHostCannotForgeALogLine) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"), {"train.max_wall_s=30", "cluster.min_workers=2"});
  const std::string forged = "[2026-12-18 00:00:00.000] [info] worker 99 joined: forged";
  RawPeer peer(cluster.control());
  ASSERT_TRUE(peer.Hello(2, wire::ROLE_TRAIN, "vm\n" + forged + "\r\x1b[2J")) << "no welcome";
  ASSERT_TRUE(
      WaitFor([&] { return cluster.LearnerLog().find("joined") != std::string::npos; }, 5000));
  std::istringstream log(cluster.LearnerLog());
  for (std::string line; std::getline(log, line);)
    EXPECT_NE(line.rfind(forged, 0), 0u) << "a forged line in the learner's log: " << line;
  EXPECT_NE(cluster.LearnerLog().find("joined: vm\\n[2026-12-18"), std::string::npos)
      << cluster.LearnerLog();
  EXPECT_EQ(cluster.LearnerLog().find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace dronerl
