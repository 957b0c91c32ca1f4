// The A* agent's map: LiDAR hits at the locked altitude become blocked cells, stamped into two
// inflated layers the planner searches (the agent's clearance, and a tight one: the drone's
// radius only, for when the first leaves no way out). Unknown cells stay unknown, which the
// planner treats as free: the agent plans optimistically and re-plans on what it sees.
//   LidarScan -> hit cells (raw) -> InflationOffsets stamps -> inflated(), tight()
// With a decay time (astar.map_decay_s, for moving obstacles), a hit cell is forgotten once a
// ray has passed through it and it has not been hit for that long, and the cells only it
// blocked become unknown again: a place where something was, and is seen empty now, stops
// being treated as blocked. Cells out of sight (occluded, out of range) are never forgotten.
#pragma once

#include <cstdint>
#include <vector>

#include "common/plan/occupancy_grid.h"
#include "common/sim/lidar.h"

namespace dronerl {

class LidarGridMap {
 public:
  // `empty` fixes the grid's geometry (EmptyTownGrid); its border ring is blocked and never
  // decays. decay_s 0: hits are kept until Reset (a static town).
  LidarGridMap(const OccupancyGrid& empty, double inflate_radius_m, double tight_radius_m,
               double decay_s = 0.0);

  void Reset();  // forgets every hit (a new route)

  // Adds the hits of one sweep taken at sim time now_s (rays that hit nothing add nothing); a
  // hit on a cell already blocked refreshes it. With decay, also notes the hit cells this
  // sweep's rays passed through. Returns how many cells of the inflated layer became blocked,
  // so the caller knows whether its path may be affected.
  int Insert(const LidarScan& scan, double now_s = 0.0);
  // Adds one obstacle point; same return value.
  int InsertPoint(PlanePoint p, double now_s = 0.0);
  // With a decay time, after a scan's sweeps: forgets the hit cells a ray has passed through
  // since their last hit, when that hit is more than decay_s before now_s. Returns how many
  // inflated cells became passable again (0 without decay).
  int Decay(double now_s);

  bool decays() const { return decay_s_ > 0.0; }
  const OccupancyGrid& seen() const { return seen_; }          // raw hit cells
  const OccupancyGrid& inflated() const { return inflated_; }  // the agent's clearance
  const OccupancyGrid& tight() const { return tight_; }        // the drone's radius only

 private:
  // With decay: stamps (+1) or unstamps (-1) hit cell c into both layers' cover counts;
  // returns how many inflated cells changed between blocked and not.
  int Cover(GridCell c, int delta);

  OccupancyGrid seen_;
  OccupancyGrid inflated_;
  OccupancyGrid tight_;
  OccupancyGrid empty_inflated_;  // the border only, inflated: what Reset restores
  OccupancyGrid empty_tight_;
  std::vector<GridCell> inflate_offsets_;
  std::vector<GridCell> tight_offsets_;
  // With decay: notes, for every hit cell out of this sweep's hits, whether a ray of `scan`
  // went past it (the ray nearest its bearing reaches a cell beyond it).
  void NotePassed(const LidarScan& scan, double now_s);

  // Decay only: how many hit cells cover each cell of each layer (a cell unblocks when its
  // count returns to 0), when each hit cell was last hit and last passed through, and the
  // hit cells (indices into seen_).
  double decay_s_ = 0.0;
  std::vector<uint16_t> inflated_cover_;
  std::vector<uint16_t> tight_cover_;
  std::vector<double> last_hit_s_;
  std::vector<double> last_passed_s_;
  std::vector<int> hit_cells_;
};

}  // namespace dronerl
