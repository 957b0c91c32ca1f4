// `dronerl report`: Table 1 from real report files, and clear errors for bad ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tools/commands.h"

namespace dronerl {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(ReportTest, SideBySideWithPaperColumns) {
  const auto a = Write("dronerl_rep_a.json",
                       R"({"agent": "astar", "routes": 1000, "reached_pct": 99.1,
                           "flight_time_mean_s": 40.5, "spl": 0.91})");
  const auto b = Write("dronerl_rep_b.json",
                       R"({"agent": "policy", "routes": 1000, "reached_pct": 93.4,
                           "crash_floor_pct": 0.1})");
  const std::string md = RenderReportTable({a, b});
  EXPECT_NE(md.find("| astar (1000 routes) | policy (1000 routes) | paper A* | paper A2C |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Reach target | 99.10 % | 93.40 % | 98.20 % | 62.50 % |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| SPL (success weighted by path length) | 0.91 | – |"), std::string::npos)
      << md;
}

TEST(ReportTest, RejectsFilesThatAreNotReports) {
  const auto bad = Write("dronerl_rep_bad.json", R"({"hello": 1})");
  EXPECT_THROW(RenderReportTable({bad}), std::runtime_error);
  const auto garbage = Write("dronerl_rep_garbage.json", "{[[[");
  EXPECT_THROW(RenderReportTable({garbage}), std::runtime_error);
}

}  // namespace
}  // namespace dronerl
