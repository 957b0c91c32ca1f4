// Readers of the Moving AI Lab grid benchmark formats (movingai.com/benchmarks): a .map file
// becomes an OccupancyGrid, a .scen file a list of start/goal pairs with optimal lengths.
// Rules: (0,0) is the top-left cell, x the column, y the row; `.`, `G` and `S` are passable,
// `@`, `O`, `T` and `W` blocked.
#pragma once

#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/plan/grid_planner.h"
#include "common/plan/occupancy_grid.h"

namespace dronerl {

// A malformed benchmark file; the message names the file, the line and what is wrong.
class MovingAiFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MovingAiScenario {
  int bucket = 0;
  std::string map_name;
  int map_width = 0;
  int map_height = 0;
  GridCell start;
  GridCell goal;
  double optimal_length = 0.0;
};

// `source` names the input in error messages; text after the last map row is ignored. Grid cells
// are 1 m with the origin at (0, 0), so grid cell (x, y) is the map's column x and row y; every
// cell is kFree or kBlocked.
OccupancyGrid ParseMovingAiMap(std::istream& in, const std::string& source);
OccupancyGrid LoadMovingAiMap(const std::string& path);  // MovingAiFormatError if unreadable

// Checks the "version" header and every line's fields; it does not check the points against a
// map (ValidateScenarios does).
std::vector<MovingAiScenario> ParseMovingAiScenarios(std::istream& in, const std::string& source);
std::vector<MovingAiScenario> LoadMovingAiScenarios(const std::string& path);

// Throws MovingAiFormatError naming the first scenario whose map size differs from `map`'s, or
// whose start or goal is outside the map or on a blocked cell.
void ValidateScenarios(const std::vector<MovingAiScenario>& scenarios, const OccupancyGrid& map,
                       const std::string& source);

// The planner's figures on a benchmark: a scenario is a mismatch when no path is found or the
// found length differs from the file's optimal length by more than 1e-4 relative (the files
// round to 8 decimals).
struct MovingAiCheck {
  int scenarios = 0;
  int solved = 0;
  int mismatches = 0;
  double mean_ms = 0.0;
  double max_ms = 0.0;
  double expansions_mean = 0.0;
  std::string first_mismatch;  // "" when none: which scenario, expected and found lengths
};

// Runs `planner` on every scenario (ValidateScenarios first). Uses and resets planner.stats().
MovingAiCheck CheckMovingAiScenarios(const OccupancyGrid& map,
                                     const std::vector<MovingAiScenario>& scenarios,
                                     GridPlanner& planner);

}  // namespace dronerl
