// The grid planner against the Moving AI "arena" benchmark, plus its rules (no corner cutting,
// expansion cap, generation reuse), line of sight, inflation and the benchmark readers' errors.
#include "common/plan/grid_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/plan/movingai.h"
#include "common/plan/occupancy_grid.h"

namespace dronerl {
namespace {

const std::string kBenchmarkDir =
    std::string(DRONERL_SOURCE_DIR) + "/../shared/benchmarks/movingai";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("dronerl_grid_" + name);
  std::ofstream(path) << text;
  return path.string();
}

// Parses `grid` rows ('#' blocked, '.' free) into a 1 m grid; row 0 is y = 0.
OccupancyGrid GridOf(const std::vector<std::string>& rows) {
  OccupancyGrid g(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), 1.0, {},
                  CellState::kFree);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (rows[y][x] == '#') g.Set({x, y}, CellState::kBlocked);
    }
  }
  return g;
}

TEST(GridPlannerTest, ArenaBenchmarkReproducesEveryOptimalLength) {
  if (!std::filesystem::exists(kBenchmarkDir + "/arena.map")) {
    GTEST_SKIP() << "Moving AI benchmark folder absent: " << kBenchmarkDir;
  }
  const OccupancyGrid map = LoadMovingAiMap(kBenchmarkDir + "/arena.map");
  const auto scenarios = LoadMovingAiScenarios(kBenchmarkDir + "/arena.map.scen");
  ValidateScenarios(scenarios, map, "arena.map.scen");
  GridPlanner planner;
  const MovingAiCheck check = CheckMovingAiScenarios(map, scenarios, planner);
  EXPECT_EQ(check.scenarios, 130);
  EXPECT_EQ(check.solved, 130);
  EXPECT_EQ(check.mismatches, 0) << check.first_mismatch;
  EXPECT_GT(check.expansions_mean, 0.0);
}

TEST(GridPlannerTest, RefusesCornerCutting) {
  GridPlanner planner;
  // (0,0) -> (1,1) diagonally would graze the blocked corner cell (1,0).
  const OccupancyGrid one = GridOf({".#", ".."});
  const PlanResult r = planner.Plan(one, {0, 0}, {1, 1});
  ASSERT_TRUE(r.found());
  EXPECT_DOUBLE_EQ(r.length_cells, 2.0);
  EXPECT_EQ(r.cells, (std::vector<GridCell>{{0, 0}, {0, 1}, {1, 1}}));
  // Two blocked corners: the cells touch only at a corner, which is not a passage.
  const OccupancyGrid two = GridOf({".#", "#."});
  EXPECT_EQ(planner.Plan(two, {0, 0}, {1, 1}).status, PlanStatus::kNoPath);
  // With both corners free the diagonal is taken.
  const PlanResult open = planner.Plan(GridOf({"..", ".."}), {0, 0}, {1, 1});
  EXPECT_NEAR(open.length_cells, std::sqrt(2.0), 1e-12);
  EXPECT_EQ(open.cells.size(), 2u);
}

TEST(GridPlannerTest, ExpansionCapGivesAClearNoPathResult) {
  // A wall splits the grid: the goal is unreachable.
  std::vector<std::string> rows(60, std::string(60, '.'));
  for (auto& row : rows) row[30] = '#';
  const OccupancyGrid g = GridOf(rows);
  GridPlanner capped(100);
  const PlanResult r = capped.Plan(g, {2, 2}, {50, 50});
  EXPECT_EQ(r.status, PlanStatus::kExpansionCap);
  EXPECT_EQ(r.expansions, 100);
  EXPECT_TRUE(r.cells.empty());
  GridPlanner full;
  const PlanResult all = full.Plan(g, {2, 2}, {50, 50});
  EXPECT_EQ(all.status, PlanStatus::kNoPath);
  EXPECT_EQ(all.expansions, 30 * 60);  // every cell left of the wall, once
  EXPECT_STREQ(PlanStatusName(all.status), "no_path");
  EXPECT_EQ(full.Plan(g, {30, 5}, {50, 50}).status, PlanStatus::kBlockedEndpoint);
  EXPECT_EQ(full.Plan(g, {-1, 5}, {50, 50}).status, PlanStatus::kBlockedEndpoint);
}

TEST(GridPlannerTest, GenerationReuseGivesIdenticalResults) {
  if (!std::filesystem::exists(kBenchmarkDir + "/arena.map")) {
    GTEST_SKIP() << "Moving AI benchmark folder absent: " << kBenchmarkDir;
  }
  OccupancyGrid map = LoadMovingAiMap(kBenchmarkDir + "/arena.map");
  const auto scenarios = LoadMovingAiScenarios(kBenchmarkDir + "/arena.map.scen");
  GridPlanner reused;
  for (int round = 0; round < 2; ++round) {
    for (size_t i = 0; i < scenarios.size(); ++i) {
      const auto& s = scenarios[round == 0 ? i : scenarios.size() - 1 - i];
      GridPlanner fresh;
      const PlanResult a = reused.Plan(map, s.start, s.goal);
      const PlanResult b = fresh.Plan(map, s.start, s.goal);
      ASSERT_EQ(a.cells, b.cells);
      ASSERT_EQ(a.expansions, b.expansions);
      ASSERT_EQ(a.length_cells, b.length_cells);
    }
  }
  EXPECT_EQ(reused.generation(), 2 * scenarios.size());
  // The grid may change between searches: blocking a cell of the path gives a fresh answer.
  const auto& s = scenarios.back();
  const PlanResult before = reused.Plan(map, s.start, s.goal);
  map.Set(before.cells[before.cells.size() / 2], CellState::kBlocked);
  const PlanResult after = reused.Plan(map, s.start, s.goal);
  GridPlanner fresh;
  EXPECT_EQ(after.cells, fresh.Plan(map, s.start, s.goal).cells);
  EXPECT_GE(after.length_cells, before.length_cells);
}

TEST(GridPlannerTest, TiesBreakTowardsLargerG) {
  // On an open grid every straight-then-diagonal path is optimal; preferring deep nodes walks
  // straight to the goal, expanding only the cells of the path.
  std::vector<std::string> rows(40, std::string(40, '.'));
  GridPlanner planner;
  const PlanResult r = planner.Plan(GridOf(rows), {0, 0}, {39, 20});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length_cells, 19.0 + 20.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(r.expansions, static_cast<int>(r.cells.size()) - 1);
}

TEST(GridPlannerTest, LineOfSightAndShortening) {
  const OccupancyGrid g = GridOf({
      "..........",
      "..........",
      "....#.....",
      "....#.....",
      "..........",
  });
  EXPECT_TRUE(LineOfSight(g, {0, 0}, {9, 4}) == false);  // crosses the wall at (4, 2)
  EXPECT_TRUE(LineOfSight(g, {0, 0}, {9, 0}));
  EXPECT_TRUE(LineOfSight(g, {0, 0}, {9, 1}));
  // Exactly through the corner of a blocked cell is refused, like a corner-cutting move.
  EXPECT_FALSE(LineOfSight(GridOf({".#", ".."}), {0, 0}, {1, 1}));
  EXPECT_TRUE(LineOfSight(GridOf({"..", ".."}), {0, 0}, {1, 1}));

  GridPlanner planner;
  const PlanResult r = planner.Plan(g, {0, 3}, {9, 3});
  ASSERT_TRUE(r.found());
  const auto shortened = ShortenPath(g, r.cells);
  EXPECT_EQ(shortened.front(), r.cells.front());
  EXPECT_EQ(shortened.back(), r.cells.back());
  EXPECT_LT(shortened.size(), r.cells.size());
  EXPECT_LE(PathLengthCells(shortened), r.length_cells + 1e-9);
  for (size_t i = 1; i < shortened.size(); ++i) {
    EXPECT_TRUE(LineOfSight(g, shortened[i - 1], shortened[i]));
  }
  const auto straight = ShortenPath(g, planner.Plan(g, {0, 0}, {9, 1}).cells);
  EXPECT_EQ(straight, (std::vector<GridCell>{{0, 0}, {9, 1}}));
}

TEST(OccupancyGridTest, TransformsAndInflation) {
  OccupancyGrid g(20, 10, 0.5, {-5.0, -2.5}, CellState::kUnknown);
  EXPECT_EQ(g.WorldToCell({-5.0, -2.5}), (GridCell{0, 0}));
  EXPECT_EQ(g.WorldToCell({-4.76, -2.26}), (GridCell{0, 0}));
  EXPECT_EQ(g.WorldToCell({-5.01, 0.0}), (GridCell{-1, 5}));
  const PlanePoint c = g.CellCenter({3, 4});
  EXPECT_DOUBLE_EQ(c.x, -5.0 + 1.75);
  EXPECT_DOUBLE_EQ(c.y, -2.5 + 2.25);
  EXPECT_EQ(g.WorldToCell(c), (GridCell{3, 4}));
  EXPECT_TRUE(g.Passable({3, 4}));    // unknown counts as free
  EXPECT_FALSE(g.Passable({20, 4}));  // outside is blocked

  EXPECT_EQ(InflationOffsets(0.0, 1.0).size(), 1u);
  EXPECT_EQ(InflationOffsets(0.5, 1.0).size(), 9u);  // the neighbours touch the cell
  EXPECT_EQ(InflationOffsets(1.0, 1.0).size(), 9u);  // two cells over is exactly 1 away
  EXPECT_EQ(InflationOffsets(1.01, 1.0).size(), 21u);
  EXPECT_EQ(InflationOffsets(0.8, 0.5).size(), 25u);  // 0.5 m cells: +-2 cells, corners 0.71 m
  g.Set({10, 5}, CellState::kBlocked);
  const OccupancyGrid inflated = Inflated(g, 0.6);  // 1.2 cells
  EXPECT_EQ(inflated.CountCells(CellState::kBlocked), 21);
  EXPECT_EQ(inflated.at({12, 4}), CellState::kBlocked);
  EXPECT_EQ(inflated.at({12, 3}), CellState::kUnknown);
  EXPECT_EQ(inflated.at({13, 5}), CellState::kUnknown);
  EXPECT_EQ(g.CountCells(CellState::kBlocked), 1);  // the source is untouched
  EXPECT_THROW(OccupancyGrid(0, 3), std::invalid_argument);
}

std::string MapError(const std::string& text) {
  try {
    LoadMovingAiMap(WriteTemp("bad.map", text));
  } catch (const MovingAiFormatError& e) {
    return e.what();
  }
  return "";
}

std::string ScenError(const std::string& text) {
  try {
    const auto scen = LoadMovingAiScenarios(WriteTemp("bad.scen", text));
    ValidateScenarios(scen, GridOf({"...", ".#.", "..."}), "bad.scen");
  } catch (const MovingAiFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(MovingAiTest, MalformedFilesGiveClearErrors) {
  EXPECT_NE(
      MapError("type octile\nheight 2\nwidth 3\nmap\n...\n").find(":6: map ends after 1 of 2"),
      std::string::npos);
  EXPECT_NE(
      MapError("type octile\nheight 1\nwidth 3\nmap\n..\n").find(":5: row has 2 cells, width is 3"),
      std::string::npos);
  EXPECT_NE(MapError("type octile\nheight 1\nwidth 3\nmap\n.x.\n")
                .find("unknown terrain 'x' at column 1"),
            std::string::npos);
  EXPECT_NE(MapError("type octile\nwidth 3\nheight 1\nmap\n...\n").find(":2: expected 'height N'"),
            std::string::npos);
  EXPECT_NE(MapError("hello\n").find(":1: expected 'type octile'"), std::string::npos);
  EXPECT_NE(MapError("type octile\nheight -4\nwidth 3\nmap\n").find("N > 0"), std::string::npos);
  EXPECT_EQ(MapError("type octile\nheight 1\nwidth 3\nmap\n.T@\n"), "");

  EXPECT_NE(ScenError("").find(":1: empty file"), std::string::npos);
  EXPECT_NE(ScenError("verzion 1\n").find(":1: expected 'version 1'"), std::string::npos);
  EXPECT_NE(ScenError("version 1\n0\tm.map\t3\t3\t0\t0\t2\n").find(":2: expected 'bucket map"),
            std::string::npos);
  EXPECT_NE(ScenError("version 1\n0 m.map 3 3 0 0 2 2 2.8 extra\n").find(":2: expected"),
            std::string::npos);
  EXPECT_NE(ScenError("version 1\n0 m.map 3 3 0 0 2 2 -1\n").find("finite number >= 0"),
            std::string::npos);
  EXPECT_NE(ScenError("version 1\n0 m.map 4 3 0 0 2 2 2.8\n").find("scenario 1: map size 4x3"),
            std::string::npos);
  EXPECT_NE(ScenError("version 1\n0 m.map 3 3 0 0 1 1 2.8\n").find("goal (1, 1) is on a blocked"),
            std::string::npos);
  EXPECT_NE(ScenError("version 1\n0 m.map 3 3 0 5 2 2 2.8\n").find("start (0, 5) is outside"),
            std::string::npos);
  EXPECT_EQ(ScenError("version 1\n\n0 m.map 3 3 0 0 2 2 2.82842712\n"), "");
  EXPECT_NE(MapError("").find(":1:"), std::string::npos);
  try {
    LoadMovingAiMap("/nonexistent/dronerl.map");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const MovingAiFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace dronerl
