// The town as the A* agent's grid would show it with everything already seen: the reference
// ("known map") shortest path of a route, which SPL (success weighted by path length) needs.
//   Town + altitude -> blocked cells (as the LiDAR sweeps would hit them) -> inflated grid
//   -> A* + line of sight -> reference length
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "common/agents/eval_options.h"
#include "common/agents/eval_report.h"
#include "common/plan/grid_planner.h"
#include "common/plan/occupancy_grid.h"
#include "common/sim/town.h"
#include "common/sim/world.h"

namespace dronerl {

// An all-unknown grid covering the world limits in plan view at `cell_m`; cells beyond the
// limits do not exist (and so are blocked for the planner).
OccupancyGrid EmptyTownGrid(const Town& town, double cell_m);

// Altitudes at which the agent's LiDAR sweeps (astar.lidar_sweeps about `altitude_m`).
std::vector<double> SweepAltitudes(double altitude_m, double drone_radius_m,
                                   const AStarOptions& options);

// The drone's clearance: its radius plus the margin; the radius the agent inflates by.
double InflationRadius(double drone_radius_m, const AStarOptions& options);

// Marks the outermost ring of cells blocked: the world's side limits are walls to keep off.
void BlockBorder(OccupancyGrid& grid);

// The true town at the locked altitude: a cell is blocked when an obstacle crosses it at one of
// the sweep altitudes (as a perfect LiDAR would see it), plus the border; then inflated by
// InflationRadius.
OccupancyGrid KnownTownGrid(const Town& town, double altitude_m, double drone_radius_m,
                            const AStarOptions& options);

struct ReferencePath {
  bool found = false;
  double length_m = 0.0;           // horizontal path plus the altitude change
  std::vector<PlanePoint> points;  // start ... target in plan view (shortened)
};

// The known-map shortest path of `route` as the A* agent flies it: the altitude change to the
// target's altitude, then the line-of-sight-shortened A* path on KnownTownGrid at that
// altitude, from the start's to the target's plan position. Not found when the planner finds
// no path (for example an endpoint inside the inflated obstacles).
ReferencePath KnownMapShortestPath(const Town& town, const Route& route, double drone_radius_m,
                                   const AStarOptions& options, GridPlanner& planner);

// KnownMapShortestPath for many routes, building each altitude's grid once. Thread-safe: any
// number of threads may call Length at once (grids are built under a lock, then read-only).
class ReferencePathCache {
 public:
  ReferencePathCache(std::shared_ptr<const World> world, const AStarOptions& options);
  // The reference length in metres of `route`, or a negative number when none exists.
  double Length(const Route& route, GridPlanner& planner);

 private:
  const OccupancyGrid& GridAt(double altitude_m);

  std::shared_ptr<const World> world_;
  AStarOptions options_;
  std::mutex mutex_;
  std::map<double, std::unique_ptr<OccupancyGrid>> grids_;  // by altitude; never erased
};

// Sets reference_length_m of every result (routes of `set`, by RouteResult::route) to its
// known-map shortest path, for SPL; any agent's results. One thread; about 0.1 ms a route once
// the few altitudes' grids are built. Returns the figures of its searches.
PlannerStats AddReferenceLengths(const std::shared_ptr<const World>& world,
                                 const AStarOptions& options, const std::string& set,
                                 std::span<RouteResult> results);

// Length of a plan-view polyline in metres.
double PolylineLength(const std::vector<PlanePoint>& points);

// A cell path as plan-view points with the first and last replaced by exact `from` and `to`.
std::vector<PlanePoint> PathPoints(const OccupancyGrid& grid, const std::vector<GridCell>& cells,
                                   PlanePoint from, PlanePoint to);

}  // namespace dronerl
