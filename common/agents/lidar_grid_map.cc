#include "common/agents/lidar_grid_map.h"

#include "common/agents/known_town_grid.h"

namespace dronerl {

LidarGridMap::LidarGridMap(const OccupancyGrid& empty, double inflate_radius_m,
                           double tight_radius_m)
    : inflate_offsets_(InflationOffsets(inflate_radius_m, empty.cell_m())),
      tight_offsets_(InflationOffsets(tight_radius_m, empty.cell_m())) {
  OccupancyGrid border = empty;
  BlockBorder(border);
  seen_ = border;
  empty_inflated_ = Inflated(border, inflate_radius_m);
  empty_tight_ = Inflated(border, tight_radius_m);
  Reset();
}

void LidarGridMap::Reset() {
  OccupancyGrid border = seen_;
  border.Fill(CellState::kUnknown);
  BlockBorder(border);
  seen_ = std::move(border);
  inflated_ = empty_inflated_;
  tight_ = empty_tight_;
}

int LidarGridMap::InsertPoint(PlanePoint p) {
  const GridCell c = seen_.WorldToCell(p);
  if (!seen_.InBounds(c) || seen_.at(c) == CellState::kBlocked) return 0;
  seen_.Set(c, CellState::kBlocked);
  int added = 0;
  for (const GridCell& o : inflate_offsets_) {
    const GridCell n{c.x + o.x, c.y + o.y};
    if (inflated_.InBounds(n) && inflated_.at(n) != CellState::kBlocked) {
      inflated_.Set(n, CellState::kBlocked);
      ++added;
    }
  }
  StampBlocked(tight_, c, tight_offsets_);
  return added;
}

int LidarGridMap::Insert(const LidarScan& scan) {
  int added = 0;
  for (size_t i = 0; i < scan.hit.size(); ++i) {
    if (scan.hit[i]) added += InsertPoint({scan.hit_points[i].x(), scan.hit_points[i].y()});
  }
  return added;
}

}  // namespace dronerl
