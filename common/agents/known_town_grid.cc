#include "common/agents/known_town_grid.h"

#include <algorithm>
#include <cmath>

namespace dronerl {

OccupancyGrid EmptyTownGrid(const Town& town, double cell_m) {
  const Eigen::Vector3d extent = town.limits.max - town.limits.min;
  const int width = std::max(1, static_cast<int>(std::ceil(extent.x() / cell_m - 1e-9)));
  const int height = std::max(1, static_cast<int>(std::ceil(extent.y() / cell_m - 1e-9)));
  return OccupancyGrid(width, height, cell_m, {town.limits.min.x(), town.limits.min.y()},
                       CellState::kUnknown);
}

std::vector<double> SweepAltitudes(double altitude_m, double drone_radius_m,
                                   const AStarOptions& options) {
  if (options.lidar_sweeps == 1) return {altitude_m};
  const double offset = drone_radius_m + options.vertical_margin_m;
  return {altitude_m - offset, altitude_m, altitude_m + offset};
}

double InflationRadius(double drone_radius_m, const AStarOptions& options) {
  return drone_radius_m + options.inflate_margin_m;
}

void BlockBorder(OccupancyGrid& grid) {
  for (int x = 0; x < grid.width(); ++x) {
    grid.Set({x, 0}, CellState::kBlocked);
    grid.Set({x, grid.height() - 1}, CellState::kBlocked);
  }
  for (int y = 0; y < grid.height(); ++y) {
    grid.Set({0, y}, CellState::kBlocked);
    grid.Set({grid.width() - 1, y}, CellState::kBlocked);
  }
}

OccupancyGrid KnownTownGrid(const Town& town, double altitude_m, double drone_radius_m,
                            const AStarOptions& options) {
  OccupancyGrid raw = EmptyTownGrid(town, options.cell_m);
  raw.Fill(CellState::kFree);
  const std::vector<double> sweeps = SweepAltitudes(altitude_m, drone_radius_m, options);
  const double half = 0.5 * options.cell_m;
  for (const Obstacle& o : town.obstacles) {
    const GridCell lo = raw.WorldToCell(
        {o.centre.x() - o.half_extents.x() - half, o.centre.y() - o.half_extents.y() - half});
    const GridCell hi = raw.WorldToCell(
        {o.centre.x() + o.half_extents.x() + half, o.centre.y() + o.half_extents.y() + half});
    for (double z : sweeps) {
      if (std::abs(z - o.centre.z()) > o.half_extents.z()) continue;  // the sweep passes by
      for (int y = std::max(0, lo.y); y <= std::min(raw.height() - 1, hi.y); ++y) {
        for (int x = std::max(0, lo.x); x <= std::min(raw.width() - 1, hi.x); ++x) {
          // The obstacle's cross-section at z touches the cell's square: test the square's
          // nearest point to the obstacle's axis-aligned box, then the exact distance from the
          // cell centre within the square's half diagonal (exact for boxes, and conservative
          // by at most that half diagonal for round shapes).
          const PlanePoint c = raw.CellCenter({x, y});
          const double d = o.DistanceTo(Eigen::Vector3d(c.x, c.y, z));
          if (d <= half * std::sqrt(2.0)) raw.Set({x, y}, CellState::kBlocked);
        }
      }
    }
  }
  BlockBorder(raw);
  return Inflated(raw, InflationRadius(drone_radius_m, options));
}

double PolylineLength(const std::vector<PlanePoint>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) {
    length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  }
  return length;
}

std::vector<PlanePoint> PathPoints(const OccupancyGrid& grid, const std::vector<GridCell>& cells,
                                   PlanePoint from, PlanePoint to) {
  std::vector<PlanePoint> points;
  points.reserve(cells.size());
  for (const GridCell& c : cells) points.push_back(grid.CellCenter(c));
  if (!points.empty()) {
    points.front() = from;
    points.back() = to;
  }
  return points;
}

namespace {

ReferencePath KnownMapShortestPath(const OccupancyGrid& grid, const Route& route,
                                   GridPlanner& planner) {
  ReferencePath path;
  const PlanePoint from{route.start.x(), route.start.y()};
  const PlanePoint to{route.target.x(), route.target.y()};
  const PlanResult r = planner.Plan(grid, grid.WorldToCell(from), grid.WorldToCell(to));
  if (!r.found()) return path;
  path.found = true;
  path.points = PathPoints(grid, ShortenPath(grid, r.cells), from, to);
  path.length_m = PolylineLength(path.points) + std::abs(route.target.z() - route.start.z());
  return path;
}

}  // namespace

ReferencePath KnownMapShortestPath(const Town& town, const Route& route, double drone_radius_m,
                                   const AStarOptions& options, GridPlanner& planner) {
  const OccupancyGrid grid = KnownTownGrid(town, route.target.z(), drone_radius_m, options);
  return KnownMapShortestPath(grid, route, planner);
}

ReferencePathCache::ReferencePathCache(std::shared_ptr<const World> world,
                                       const AStarOptions& options)
    : world_(std::move(world)), options_(options) {}

const OccupancyGrid& ReferencePathCache::GridAt(double altitude_m) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = grids_[altitude_m];
  if (!slot) {
    slot = std::make_unique<OccupancyGrid>(
        KnownTownGrid(world_->town(), altitude_m, world_->options().drone.radius_m, options_));
  }
  return *slot;
}

double ReferencePathCache::Length(const Route& route, GridPlanner& planner) {
  const ReferencePath path = KnownMapShortestPath(GridAt(route.target.z()), route, planner);
  return path.found ? path.length_m : -1.0;
}

PlannerStats AddReferenceLengths(const std::shared_ptr<const World>& world,
                                 const AStarOptions& options, const std::string& set,
                                 std::span<RouteResult> results) {
  ReferencePathCache cache(world, options);
  GridPlanner planner(options.max_expansions);
  for (RouteResult& r : results)
    r.reference_length_m = cache.Length(world->route(set, r.route), planner);
  return planner.stats();
}

}  // namespace dronerl
