#include "common/plan/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dronerl {

OccupancyGrid::OccupancyGrid(int width, int height, double cell_m, PlanePoint origin,
                             CellState fill)
    : width_(width), height_(height), cell_m_(cell_m), origin_(origin) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("occupancy grid: size must be > 0");
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw std::invalid_argument("occupancy grid: cell_m must be > 0");
  }
  cells_.assign(static_cast<size_t>(width) * height, static_cast<uint8_t>(fill));
}

void OccupancyGrid::Set(GridCell c, CellState state) {
  if (InBounds(c)) cells_[Index(c)] = static_cast<uint8_t>(state);
}

void OccupancyGrid::Fill(CellState state) {
  std::fill(cells_.begin(), cells_.end(), static_cast<uint8_t>(state));
}

GridCell OccupancyGrid::WorldToCell(PlanePoint p) const {
  return {static_cast<int>(std::floor((p.x - origin_.x) / cell_m_)),
          static_cast<int>(std::floor((p.y - origin_.y) / cell_m_))};
}

PlanePoint OccupancyGrid::CellCenter(GridCell c) const {
  return {origin_.x + (c.x + 0.5) * cell_m_, origin_.y + (c.y + 0.5) * cell_m_};
}

int OccupancyGrid::CountCells(CellState state) const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), static_cast<uint8_t>(state)));
}

std::vector<GridCell> InflationOffsets(double radius_m, double cell_m) {
  const double r = std::max(0.0, radius_m) / cell_m;  // in cells
  const int reach = static_cast<int>(std::ceil(r));
  std::vector<GridCell> offsets;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      // Gap between the two cells' squares along each axis, in cells.
      const double gx = std::max(0, std::abs(dx) - 1);
      const double gy = std::max(0, std::abs(dy) - 1);
      if ((dx == 0 && dy == 0) || gx * gx + gy * gy < r * r) offsets.push_back({dx, dy});
    }
  }
  return offsets;
}

void StampBlocked(OccupancyGrid& grid, GridCell center, const std::vector<GridCell>& offsets) {
  for (const GridCell& o : offsets) grid.Set({center.x + o.x, center.y + o.y}, CellState::kBlocked);
}

OccupancyGrid Inflated(const OccupancyGrid& grid, double radius_m) {
  OccupancyGrid out = grid;
  const std::vector<GridCell> offsets = InflationOffsets(radius_m, grid.cell_m());
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (grid.at({x, y}) == CellState::kBlocked) StampBlocked(out, {x, y}, offsets);
    }
  }
  return out;
}

}  // namespace dronerl
