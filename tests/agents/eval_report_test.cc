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
  const std::string text = ReportToJson(r);
  const Json json = Json::parse(text);
  EXPECT_EQ(json["agent"], "policy") << text;
  EXPECT_EQ(json["routes"], 5);
  EXPECT_EQ(json["reached_pct"], 40.0);
  EXPECT_EQ(json["timeout_pct"], 20.0);
  EXPECT_EQ(json["out_of_bounds_pct"], 20.0);
  EXPECT_EQ(json["failed_pct"], 40.0);
  EXPECT_EQ(json["wall_s"], 1.25);
  EXPECT_EQ(json["flight_time_std_s"], 7.0711);  // sqrt(50) to 4 decimals, as before
  for (const char* key : {"crash_obstacle_pct", "crash_floor_pct", "flight_time_mean_s",
                          "path_length_mean_m", "mean_return", "spl"})
    EXPECT_TRUE(json.contains(key)) << key << " in " << text;
  EXPECT_FALSE(json.contains("sample_actions"));
  const std::string table = MarkdownTable({&r, 1});
  EXPECT_NE(table.find("| reached target | 40.0 % |"), std::string::npos) << table;
  EXPECT_NE(table.find("| flight time, mean of completed | 15.00 s |"), std::string::npos);
}

// Strings are escaped: an agent name with a quote and a backslash still gives valid JSON.
TEST(EvalReportTest, JsonEscapesItsStrings) {
  const std::vector<RouteResult> results = {{0, Outcome::kSuccess, 10.0, 100.0, 100, 10.0}};
  const EvalReport r = Aggregate("say \"hi\" \\ there", "eval", results, 0.5);
  const Json json = Json::parse(ReportToJson(r));
  EXPECT_EQ(json["agent"], "say \"hi\" \\ there");
  EXPECT_EQ(JsonLine(Json{{"a", 1}, {"b", "x"}}), "{\"a\": 1, \"b\": \"x\"}");
  EXPECT_EQ(JsonLine(Fixed(12345.6, 0)), "12346");
  EXPECT_EQ(JsonLine(Fixed(0.123456, 3)), "0.123");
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
