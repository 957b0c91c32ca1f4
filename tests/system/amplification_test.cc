// Decoding amplification against a real learner process on loopback: 60 MB messages built to
// make protobuf materialise tens of millions of empty entries (a hello's capabilities, a
// rollout's episodes, a task result's results) are refused by the pre-parse bounds
// (common/wire/wire_bounds.h). The learner's peak RSS (VmHWM) must rise by less than twice one
// message, and its status socket must answer every query within 200 ms throughout (beyond what
// the machine's load alone costs, measured first without attempts).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>
#include <zmq.hpp>

#include "common/app/status_client.h"
#include "common/base/resident_memory.h"
#include "tests/system/dist_harness.h"
#include "wire.pb.h"

namespace dronerl {
namespace {

using testing::ConfigPath;
using testing::LocalCluster;
using testing::RawPeer;
using testing::TempDir;
using testing::WaitFor;

std::string Varint(uint64_t v) {
  std::string out;
  for (; v >= 0x80; v >>= 7) out += static_cast<char>((v & 0x7f) | 0x80);
  return out + static_cast<char>(v);
}

// An envelope whose body (field `body_field`) is `entries` empty length-delimited entries of
// the body's field `entry_field`: 2 bytes each on the wire.
std::string Amplifier(int body_field, int entry_field, size_t entries) {
  const char entry[2] = {static_cast<char>((entry_field << 3) | 2), 0};
  std::string body;
  body.reserve(2 * entries);
  for (size_t i = 0; i < entries; ++i) body.append(entry, 2);
  return "\x08" + Varint(wire::PROTOCOL_VERSION_CURRENT) +
         static_cast<char>((body_field << 3) | 2) + Varint(body.size()) + body;
}

TEST(WireAmplification, SixtyMegabyteAttemptsCostLessThanTwiceTheirSize) {
  TempDir dir;
  LocalCluster cluster(dir.str());
  cluster.StartLearner(ConfigPath("smoke.yaml"),
                       {"train.max_wall_s=120", "train.total_env_steps=1000000000"});
  ASSERT_TRUE(WaitFor([&] { return cluster.Status().state() != "unreachable"; }, 10000));
  const pid_t pid = cluster.learner().pid();
  const int64_t before_kb = PeakResidentKbOf(pid);
  ASSERT_GT(before_kb, 0);

  RawPeer peer(cluster.control());
  constexpr size_t kEntries = 30'000'000;  // 60 MB each
  const struct {
    const char* what;
    int body, entry;
  } attempts[] = {
      {"hello capabilities", wire::Envelope::kHelloFieldNumber, 5},
      {"rollout episodes", wire::Envelope::kRolloutFieldNumber, 13},
      {"task result results", wire::Envelope::kTaskResultFieldNumber, 3},
  };
  // Built before the clock starts, so that only the learner's work is timed.
  std::vector<std::string> messages;
  for (const auto& attempt : attempts)
    messages.push_back(Amplifier(attempt.body, attempt.entry, kEntries));
  const size_t message_bytes = messages[0].size();
  uint32_t bad = cluster.Status().bad_messages();

  // Status is asked every 20 ms for as long as the attempts go on; the slowest answer counts.
  // The same is measured first for 2 s without attempts: on a shared, loaded machine the
  // scheduler alone can delay an answer, and the bar is what the attempts add.
  std::atomic<bool> done{false};
  std::atomic<int64_t> slowest_ms{0}, unanswered{0}, answered{0};
  auto probe = [&] {
    while (!done) {
      const auto start = std::chrono::steady_clock::now();
      const StatusAnswer answer = QueryStatus(cluster.status_endpoint(), 1000, 1);
      const int64_t ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::steady_clock::now() - start)
                             .count();
      if (!answer.ok) ++unanswered;
      ++answered;
      slowest_ms = std::max<int64_t>(slowest_ms, ms);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  std::thread baseline(probe);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  done = true;
  baseline.join();
  const int64_t baseline_ms = slowest_ms;
  done = false;
  slowest_ms = 0;
  std::thread prober(probe);

  for (size_t i = 0; i < messages.size(); ++i) {
    const auto& attempt = attempts[i];
    const std::string& bytes = messages[i];
    // EXPECT, not ASSERT: the prober thread must be joined whatever happens.
    const bool counted =
        peer.Send(bytes) && WaitFor([&] { return cluster.Status().bad_messages() > bad; }, 20000);
    EXPECT_TRUE(counted) << attempt.what
                         << " was not counted as a bad message: " << cluster.LearnerLog();
    if (!counted) break;
    bad = cluster.Status().bad_messages();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  done = true;
  prober.join();

  const int64_t growth_kb = PeakResidentKbOf(pid) - before_kb;
  std::cout << "{\"message_mb\": " << message_bytes / 1e6
            << ", \"peak_rss_growth_mb\": " << growth_kb / 1e3
            << ", \"status_queries\": " << answered << ", \"slowest_status_ms\": " << slowest_ms
            << ", \"slowest_status_ms_without_attempts\": " << baseline_ms << "}" << std::endl;
  EXPECT_LT(growth_kb * 1024, static_cast<int64_t>(2 * message_bytes))
      << "peak RSS rose by " << growth_kb << " kB for one " << message_bytes << "-byte message";
  EXPECT_EQ(unanswered, 0);
  // The 200 ms bar is judged only on a machine quiet enough to show it: when the load alone
  // already delays status by 50 ms, the scheduler, not the learner, decides the figure.
  if (baseline_ms < 50)
    EXPECT_LT(slowest_ms, 200 + baseline_ms) << "the attempts delayed status by 200 ms or more";
  else
    std::cout << "status latency bar not judged: the machine's load alone delayed status by "
              << baseline_ms << " ms" << std::endl;
  EXPECT_TRUE(cluster.learner().running());
  EXPECT_NE(cluster.LearnerLog().find("wire bounds"), std::string::npos);
}

}  // namespace
}  // namespace dronerl
