#include "common/plan/grid_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace dronerl {
namespace {

// Costs are fixed-point integers, so equal-length paths have exactly equal f and the tie-break
// works (with doubles, rounding makes f differ in the last bits along the same optimal path).
// The rounding of sqrt(2) costs at most 1.5e-7 relative; reported lengths are exact (below).
constexpr int64_t kStraightCost = 1'000'000;
constexpr int64_t kDiagonalCost = 1'414'214;

int64_t Octile(GridCell a, GridCell b) {
  const int64_t dx = std::abs(a.x - b.x);
  const int64_t dy = std::abs(a.y - b.y);
  return kDiagonalCost * std::min(dx, dy) + kStraightCost * (std::max(dx, dy) - std::min(dx, dy));
}

// Heap order: smaller f first; on equal f, larger g first (deeper nodes, fewer expansions).
bool After(int64_t fa, int64_t ga, int64_t fb, int64_t gb) {
  return fa > fb || (fa == fb && ga < gb);
}

}  // namespace

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound:
      return "found";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kExpansionCap:
      return "expansion_cap";
    case PlanStatus::kBlockedEndpoint:
      return "blocked_endpoint";
  }
  return "unknown";
}

GridPlanner::GridPlanner(int max_expansions) : max_expansions_(max_expansions) {
  if (max_expansions <= 0) throw std::invalid_argument("grid planner: max_expansions must be > 0");
}

void GridPlanner::Resize(int cells) {
  if (static_cast<int>(g_.size()) == cells) return;
  seen_gen_.assign(cells, 0);
  closed_gen_.assign(cells, 0);
  g_.assign(cells, 0);
  parent_.assign(cells, -1);
  generation_ = 0;
}

void GridPlanner::Push(HeapEntry e) {
  heap_.push_back(e);
  size_t i = heap_.size() - 1;
  while (i > 0) {
    const size_t up = (i - 1) / 2;
    if (!After(heap_[up].f, heap_[up].g, e.f, e.g)) break;
    heap_[i] = heap_[up];
    i = up;
  }
  heap_[i] = e;
}

GridPlanner::HeapEntry GridPlanner::Pop() {
  const HeapEntry top = heap_.front();
  const HeapEntry last = heap_.back();
  heap_.pop_back();
  const size_t n = heap_.size();
  if (n == 0) return top;
  size_t i = 0;
  for (;;) {
    size_t child = 2 * i + 1;
    if (child >= n) break;
    if (child + 1 < n &&
        After(heap_[child].f, heap_[child].g, heap_[child + 1].f, heap_[child + 1].g)) {
      ++child;
    }
    if (!After(last.f, last.g, heap_[child].f, heap_[child].g)) break;
    heap_[i] = heap_[child];
    i = child;
  }
  heap_[i] = last;
  return top;
}

PlanResult GridPlanner::Plan(const OccupancyGrid& grid, GridCell start, GridCell goal) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  auto finish = [&](PlanStatus status) {
    result.status = status;
    result.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++stats_.searches;
    stats_.expansions += result.expansions;
    stats_.total_ms += result.ms;
    stats_.max_ms = std::max(stats_.max_ms, result.ms);
    return result;
  };
  if (!grid.Passable(start) || !grid.Passable(goal)) return finish(PlanStatus::kBlockedEndpoint);

  Resize(grid.width() * grid.height());
  if (++generation_ == 0) {  // wrapped after 2^32 searches: start the stamps afresh
    std::fill(seen_gen_.begin(), seen_gen_.end(), 0);
    std::fill(closed_gen_.begin(), closed_gen_.end(), 0);
    generation_ = 1;
  }
  const uint32_t gen = generation_;
  heap_.clear();

  const int s = grid.Index(start);
  const int goal_index = grid.Index(goal);
  seen_gen_[s] = gen;
  g_[s] = 0;
  parent_[s] = -1;
  Push({Octile(start, goal), 0, s});

  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!heap_.empty()) {
    const HeapEntry top = Pop();
    if (closed_gen_[top.index] == gen || top.g > g_[top.index]) continue;  // stale entry
    closed_gen_[top.index] = gen;
    if (top.index == goal_index) break;
    if (result.expansions >= max_expansions_) return finish(PlanStatus::kExpansionCap);
    ++result.expansions;

    const GridCell c = grid.CellOf(top.index);
    bool straight_ok[4];
    for (int k = 0; k < 8; ++k) {
      const GridCell n{c.x + kDx[k], c.y + kDy[k]};
      bool ok = grid.Passable(n);
      if (k < 4) {
        straight_ok[k] = ok;
      } else {
        // No corner cutting: both straight neighbours on the way must be passable.
        ok = ok && straight_ok[kDx[k] > 0 ? 0 : 1] && straight_ok[kDy[k] > 0 ? 2 : 3];
      }
      if (!ok) continue;
      const int ni = grid.Index(n);
      if (closed_gen_[ni] == gen) continue;
      const int64_t ng = top.g + (k < 4 ? kStraightCost : kDiagonalCost);
      if (seen_gen_[ni] == gen && ng >= g_[ni]) continue;
      seen_gen_[ni] = gen;
      g_[ni] = ng;
      parent_[ni] = top.index;
      Push({ng + Octile(n, goal), ng, ni});
    }
  }
  if (closed_gen_[goal_index] != gen) return finish(PlanStatus::kNoPath);

  for (int i = goal_index; i != -1; i = parent_[i]) result.cells.push_back(grid.CellOf(i));
  std::reverse(result.cells.begin(), result.cells.end());
  result.length_cells = PathLengthCells(result.cells);  // exact: straight 1, diagonal sqrt(2)
  return finish(PlanStatus::kFound);
}

bool LineOfSight(const OccupancyGrid& grid, GridCell a, GridCell b) {
  // Grid traversal of the segment between cell centres, in doubled units so the decision
  // "which cell boundary comes first" is exact integer arithmetic.
  int x = a.x;
  int y = a.y;
  const int dx = std::abs(b.x - a.x);
  const int dy = std::abs(b.y - a.y);
  const int sx = b.x > a.x ? 1 : -1;
  const int sy = b.y > a.y ? 1 : -1;
  if (!grid.Passable({x, y})) return false;
  int error = dx - dy;
  for (int n = dx + dy; n > 0; --n) {
    if (error > 0) {
      x += sx;
      error -= 2 * dy;
    } else if (error < 0) {
      y += sy;
      error += 2 * dx;
    } else {
      // Exactly through a corner: both cells beside it must be passable, then go diagonal.
      if (!grid.Passable({x + sx, y}) || !grid.Passable({x, y + sy})) return false;
      x += sx;
      y += sy;
      error += 2 * (dx - dy);
      --n;
    }
    if (!grid.Passable({x, y})) return false;
  }
  return true;
}

std::vector<GridCell> ShortenPath(const OccupancyGrid& grid, const std::vector<GridCell>& path) {
  if (path.size() <= 2) return path;
  std::vector<GridCell> out{path.front()};
  size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    // Walk on while the cells stay in sight; the next cell of a grid path always is. Stopping
    // at the first cell out of sight keeps this linear in the path's length per kept cell.
    size_t next = anchor + 1;
    while (next + 1 < path.size() && LineOfSight(grid, path[anchor], path[next + 1])) ++next;
    out.push_back(path[next]);
    anchor = next;
  }
  return out;
}

double PathLengthCells(const std::vector<GridCell>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  return length;
}

}  // namespace dronerl
