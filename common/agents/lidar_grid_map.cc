// LidarGridMap: hits stamped into the inflated layers; with decay, counted stamps that can be
// taken back when a hit cell is seen empty and forgotten.
#include "common/agents/lidar_grid_map.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "common/agents/known_town_grid.h"

namespace dronerl {
namespace {
constexpr double kNever = -std::numeric_limits<double>::infinity();
}  // namespace

LidarGridMap::LidarGridMap(const OccupancyGrid& empty, double inflate_radius_m,
                           double tight_radius_m, double decay_s)
    : inflate_offsets_(InflationOffsets(inflate_radius_m, empty.cell_m())),
      tight_offsets_(InflationOffsets(tight_radius_m, empty.cell_m())),
      decay_s_(decay_s) {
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
  if (decays()) {
    const size_t cells = static_cast<size_t>(seen_.width()) * seen_.height();
    inflated_cover_.assign(cells, 0);
    tight_cover_.assign(cells, 0);
    last_hit_s_.assign(cells, kNever);
    last_passed_s_.assign(cells, kNever);
    hit_cells_.clear();
  }
}

int LidarGridMap::Cover(GridCell c, int delta) {
  int changed = 0;
  auto apply = [&](OccupancyGrid& layer, const OccupancyGrid& empty, std::vector<uint16_t>& cover,
                   const std::vector<GridCell>& offsets, bool count) {
    for (const GridCell& o : offsets) {
      const GridCell n{c.x + o.x, c.y + o.y};
      if (!layer.InBounds(n)) continue;
      uint16_t& k = cover[layer.Index(n)];
      if (delta > 0) {
        if (k++ == 0 && layer.at(n) != CellState::kBlocked) {
          layer.Set(n, CellState::kBlocked);
          changed += count;
        }
      } else if (--k == 0 && empty.at(n) != CellState::kBlocked) {
        layer.Set(n, empty.at(n));  // back to unknown, unless the border's band holds it
        changed += count;
      }
    }
  };
  apply(inflated_, empty_inflated_, inflated_cover_, inflate_offsets_, true);
  apply(tight_, empty_tight_, tight_cover_, tight_offsets_, false);
  return changed;
}

int LidarGridMap::InsertPoint(PlanePoint p, double now_s) {
  const GridCell c = seen_.WorldToCell(p);
  if (!seen_.InBounds(c)) return 0;
  if (decays()) {
    const int index = seen_.Index(c);
    const bool blocked = seen_.at(c) == CellState::kBlocked;
    if (blocked && last_hit_s_[index] == kNever) return 0;  // the border never decays
    last_hit_s_[index] = now_s;
    if (blocked) return 0;
    seen_.Set(c, CellState::kBlocked);
    hit_cells_.push_back(index);
    return Cover(c, +1);
  }
  if (seen_.at(c) == CellState::kBlocked) return 0;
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

int LidarGridMap::Insert(const LidarScan& scan, double now_s) {
  int added = 0;
  for (size_t i = 0; i < scan.hit.size(); ++i) {
    if (scan.hit[i]) added += InsertPoint({scan.hit_points[i].x(), scan.hit_points[i].y()}, now_s);
  }
  if (decays()) NotePassed(scan, now_s);
  return added;
}

void LidarGridMap::NotePassed(const LidarScan& scan, double now_s) {
  const int rays = static_cast<int>(scan.ranges_m.size());
  if (rays == 0) return;
  const double cell = seen_.cell_m();
  const PlanePoint origin = seen_.origin();
  for (const int index : hit_cells_) {
    if (last_hit_s_[index] == now_s) continue;  // hit in this scan
    const GridCell c = seen_.CellOf(index);
    const double dx = origin.x + (c.x + 0.5) * cell - scan.origin.x();
    const double dy = origin.y + (c.y + 0.5) * cell - scan.origin.y();
    const double distance = std::hypot(dx, dy);
    // Ray i points at 2 pi i / rays (common/sim/lidar.h): the one nearest the cell's bearing.
    const double turns = std::atan2(dy, dx) / (2 * std::numbers::pi);
    const int ray = ((static_cast<int>(std::lround(turns * rays)) % rays) + rays) % rays;
    if (scan.ranges_m[ray] > distance + cell) last_passed_s_[index] = now_s;
  }
}

int LidarGridMap::Decay(double now_s) {
  if (!decays()) return 0;
  int freed = 0;
  const double cutoff = now_s - decay_s_;
  size_t kept = 0;
  for (const int index : hit_cells_) {
    const double hit = last_hit_s_[index];
    if (last_passed_s_[index] > hit && hit < cutoff - 1e-9) {
      last_hit_s_[index] = kNever;
      last_passed_s_[index] = kNever;
      const GridCell c = seen_.CellOf(index);
      seen_.Set(c, CellState::kUnknown);
      freed += Cover(c, -1);
    } else {
      hit_cells_[kept++] = index;
    }
  }
  hit_cells_.resize(kept);
  return freed;
}

}  // namespace dronerl
