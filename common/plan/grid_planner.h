// A* on an 8-connected occupancy grid: start and goal cells in, the optimal cell path out.
// Octile heuristic, diagonal cost sqrt(2), no corner cutting (a diagonal move needs both
// adjacent straight cells passable), ties broken towards larger g, binary heap. The search
// state is stamped with a generation number, so a new search does not clear the whole grid.
// Plus line-of-sight shortening of a cell path on the same grid.
#pragma once

#include <cstdint>
#include <vector>

#include "common/plan/occupancy_grid.h"

namespace dronerl {

enum class PlanStatus : uint8_t {
  kFound = 0,
  kNoPath = 1,           // the search space was exhausted: start and goal are not connected
  kExpansionCap = 2,     // gave up after max_expansions; a path may exist
  kBlockedEndpoint = 3,  // start or goal is blocked or outside the grid
};
const char* PlanStatusName(PlanStatus status);  // "found", "no_path", ...

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<GridCell> cells;  // start ... goal when found, else empty
  double length_cells = 0.0;    // cost in cell units (straight 1, diagonal sqrt(2))
  int expansions = 0;           // nodes taken off the open list and expanded
  double ms = 0.0;              // wall time of this search
  bool found() const { return status == PlanStatus::kFound; }
};

// Running figures over every search a planner ran.
struct PlannerStats {
  int64_t searches = 0;
  int64_t expansions = 0;
  double total_ms = 0.0;
  double max_ms = 0.0;
  double mean_ms() const { return searches ? total_ms / searches : 0.0; }
  double expansions_mean() const { return searches ? double(expansions) / searches : 0.0; }
};

// Owns its search buffers (sized to the last grid searched) and reuses them across searches.
// One planner per thread; the grid is read-only during Plan and may change between calls
// (the A* agent adds obstacles as it discovers them).
class GridPlanner {
 public:
  // max_expansions > 0 bounds each search; past it Plan returns kExpansionCap.
  explicit GridPlanner(int max_expansions = 2'000'000);

  PlanResult Plan(const OccupancyGrid& grid, GridCell start, GridCell goal);

  const PlannerStats& stats() const { return stats_; }
  void ResetStats() { stats_ = {}; }
  uint32_t generation() const { return generation_; }

 private:
  struct HeapEntry {
    int64_t f;  // fixed-point cost (grid_planner.cc)
    int64_t g;
    int32_t index;
  };
  void Resize(int cells);
  void Push(HeapEntry e);
  HeapEntry Pop();

  int max_expansions_;
  uint32_t generation_ = 0;
  std::vector<uint32_t> seen_gen_;    // == generation_: g_ and parent_ are this search's
  std::vector<uint32_t> closed_gen_;  // == generation_: expanded in this search
  std::vector<int64_t> g_;
  std::vector<int32_t> parent_;
  std::vector<HeapEntry> heap_;  // binary min-heap on (f, -g); stale entries skipped on pop
  PlannerStats stats_;
};

// Whether the straight segment between the centres of cells a and b crosses only passable
// cells of `grid`. Walks every cell the segment touches (supercover); where it passes exactly
// through a cell corner, both cells beside the corner must be passable (no corner cutting).
bool LineOfSight(const OccupancyGrid& grid, GridCell a, GridCell b);

// Drops the cells of `path` that line of sight lets the drone skip: from each kept cell, the
// path is followed while its cells stay in sight, and the last of them is kept. Keeps the
// first and last cells; every kept segment passes only passable cells.
std::vector<GridCell> ShortenPath(const OccupancyGrid& grid, const std::vector<GridCell>& path);

// Euclidean length of a cell path, in cell units.
double PathLengthCells(const std::vector<GridCell>& path);

}  // namespace dronerl
