// A 2-D occupancy grid (free / blocked / unknown cells) with world <-> cell transforms and the
// inflation of blocked cells by a radius; the grid planner searches it, the A* agent fills it.
#pragma once

#include <cstdint>
#include <vector>

namespace dronerl {

enum class CellState : uint8_t { kFree = 0, kBlocked = 1, kUnknown = 2 };

struct GridCell {
  int x = 0;  // column
  int y = 0;  // row
  bool operator==(const GridCell&) const = default;
};

// A point of the world's horizontal plane, metres.
struct PlanePoint {
  double x = 0.0;
  double y = 0.0;
};

// Cell (x, y) covers [origin_x + x * cell, origin_x + (x + 1) * cell) on the world's x axis and
// likewise on y. A value type: copyable, not thread-safe for concurrent writes.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // width, height > 0 and cell_m > 0, else std::invalid_argument.
  OccupancyGrid(int width, int height, double cell_m = 1.0, PlanePoint origin = {},
                CellState fill = CellState::kUnknown);

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_m() const { return cell_m_; }
  PlanePoint origin() const { return origin_; }

  bool InBounds(GridCell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  int Index(GridCell c) const { return c.y * width_ + c.x; }
  GridCell CellOf(int index) const { return {index % width_, index / width_}; }

  // Out-of-bounds reads are kBlocked, so searches and line-of-sight never leave the grid.
  CellState at(GridCell c) const {
    return InBounds(c) ? static_cast<CellState>(cells_[Index(c)]) : CellState::kBlocked;
  }
  // The planner's test: unknown cells count as free (optimistic planning).
  bool Passable(GridCell c) const { return at(c) != CellState::kBlocked; }
  void Set(GridCell c, CellState state);  // ignores out-of-bounds cells
  void Fill(CellState state);

  // The cell containing a world point (may be out of bounds).
  GridCell WorldToCell(PlanePoint p) const;
  PlanePoint CellCenter(GridCell c) const;

  int CountCells(CellState state) const;
  const std::vector<uint8_t>& raw() const { return cells_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 1.0;
  PlanePoint origin_;
  std::vector<uint8_t> cells_;
};

// The cell offsets (dx, dy) of every cell some point of which lies closer than radius_m to some
// point of cell (0, 0) ({0, 0} itself included): the stamp an inflation paints around a blocked
// cell. Measured between whole cells, not centres, so a drone centre anywhere in a cell left
// free keeps more than radius_m from anything inside a blocked cell, whatever the resolution.
std::vector<GridCell> InflationOffsets(double radius_m, double cell_m);

// Marks every cell of `grid` at `offsets` around `center` blocked.
void StampBlocked(OccupancyGrid& grid, GridCell center, const std::vector<GridCell>& offsets);

// A copy of `grid` in which every cell closer than radius_m to a blocked cell (as in
// InflationOffsets) is blocked; other cells keep their state.
OccupancyGrid Inflated(const OccupancyGrid& grid, double radius_m);

}  // namespace dronerl
