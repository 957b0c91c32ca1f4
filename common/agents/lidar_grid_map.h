// The A* agent's map: LiDAR hits at the locked altitude become blocked cells, stamped into two
// inflated layers the planner searches (the agent's clearance, and a tight one: the drone's
// radius only, for when the first leaves no way out). Unknown cells stay unknown, which the
// planner treats as free: the agent plans optimistically and re-plans on what it sees.
//   LidarScan -> hit cells (raw) -> InflationOffsets stamps -> inflated(), tight()
#pragma once

#include <vector>

#include "common/plan/occupancy_grid.h"
#include "common/sim/lidar.h"

namespace dronerl {

class LidarGridMap {
 public:
  // `empty` fixes the grid's geometry (EmptyTownGrid); its border ring is blocked.
  LidarGridMap(const OccupancyGrid& empty, double inflate_radius_m, double tight_radius_m);

  void Reset();  // forgets every hit (a new route)

  // Adds the hits of one sweep (rays that hit nothing add nothing). Returns how many cells of
  // the inflated layer became blocked, so the caller knows whether its path may be affected.
  int Insert(const LidarScan& scan);
  // Adds one obstacle point; same return value.
  int InsertPoint(PlanePoint p);

  const OccupancyGrid& seen() const { return seen_; }          // raw hit cells
  const OccupancyGrid& inflated() const { return inflated_; }  // the agent's clearance
  const OccupancyGrid& tight() const { return tight_; }        // the drone's radius only

 private:
  OccupancyGrid seen_;
  OccupancyGrid inflated_;
  OccupancyGrid tight_;
  OccupancyGrid empty_inflated_;  // the border only, inflated: what Reset restores
  OccupancyGrid empty_tight_;
  std::vector<GridCell> inflate_offsets_;
  std::vector<GridCell> tight_offsets_;
};

}  // namespace dronerl
