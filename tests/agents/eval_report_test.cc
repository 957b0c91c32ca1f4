// EvalReport aggregation by hand, its JSON fields and the Table 1 layout.
#include "common/agents/eval_report.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dronerl {
namespace {

TEST(EvalReportTest, AggregatesOutcomesAndReachedFlightsByHand) {
  const std::vector<RouteResult> results = {
      {0, Outcome::kSuccess, 10.0, 100.0, 100, 150.0},
      {1, Outcome::kSuccess, 20.0, 120.0, 200, 140.0},
      {2, Outcome::kCollision, 5.0, 30.0, 50, -80.0},
      {3, Outcome::kTimeout, 120.0, 60.0, 1200, -90.0},
      {4, Outcome::kOutOfBounds, 8.0, 40.0, 80, -70.0},
  };
  const EvalReport r = Aggregate("policy", "eval", results, 1.25);
  EXPECT_EQ(r.routes, 5);
  EXPECT_DOUBLE_EQ(r.reached_pct, 40.0);
  EXPECT_DOUBLE_EQ(r.crash_obstacle_pct, 20.0);
  EXPECT_DOUBLE_EQ(r.crash_floor_pct, 0.0);
  EXPECT_DOUBLE_EQ(r.failed_pct, 40.0);
  EXPECT_DOUBLE_EQ(r.flight_time_mean_s, 15.0);
  EXPECT_NEAR(r.flight_time_std_s, std::sqrt(50.0), 1e-9);  // sample stdev of 10, 20
  EXPECT_DOUBLE_EQ(r.path_length_mean_m, 110.0);
  EXPECT_DOUBLE_EQ(r.mean_return, 10.0);
  const std::string json = ReportToJson(r);
  for (const char* key :
       {"\"agent\": \"policy\"", "\"routes\": 5", "\"reached_pct\": 40.0000",
        "\"crash_obstacle_pct\"", "\"crash_floor_pct\"", "\"timeout_pct\": 20.0000",
        "\"out_of_bounds_pct\": 20.0000", "\"failed_pct\": 40.0000", "\"flight_time_mean_s\"",
        "\"flight_time_std_s\"", "\"path_length_mean_m\"", "\"wall_s\": 1.2500"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  const std::string table = MarkdownTable({&r, 1});
  EXPECT_NE(table.find("| reached target | 40.0 % |"), std::string::npos) << table;
  EXPECT_NE(table.find("| flight time, mean of completed | 15.00 s |"), std::string::npos);
}

TEST(EvalReportTest, NoRoutesReachedGivesZeroFlightFigures) {
  const std::vector<RouteResult> results = {{0, Outcome::kGroundContact, 3.0, 5.0, 30, -100.0}};
  const EvalReport r = Aggregate("astar", "eval", results, 0.1);
  EXPECT_DOUBLE_EQ(r.crash_floor_pct, 100.0);
  EXPECT_DOUBLE_EQ(r.flight_time_mean_s, 0.0);
  EXPECT_DOUBLE_EQ(r.flight_time_std_s, 0.0);
}

}  // namespace
}  // namespace dronerl
