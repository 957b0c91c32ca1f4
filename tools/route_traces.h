// Flown-path traces for the pictures (tools/plots.py): the first K routes of an evaluation
// flown again in this process with position recording -> OUT_traces.csv with the columns
// route,t_s,x,y,z,roll,pitch,yaw, then range_NAME per sensor of env.sensors.range (t_s = 0 at
// the start point, then one row per control step; radians and metres; the ranges are what the
// agent read, noise included). The flights are the report's own: same agent, same route, same
// noise seed (common/agents/route_eval.h). `dronerl replay` draws them (tools/replay.py).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "common/agents/eval_report.h"
#include "common/agents/route_eval.h"
#include "common/sim/world.h"

namespace dronerl {

// Flies routes `ids` of `set` one by one with an agent from `make_agent` (a PolicyAgent or an
// AStarAgent; others throw std::invalid_argument) and writes their positions to `path`
// atomically. Returns the flights' results, so callers can check them against the report's.
std::vector<RouteResult> WriteRouteTraces(
    const std::filesystem::path& path, const std::shared_ptr<const World>& world,
    const std::string& set, std::span<const int> ids,
    const std::function<std::unique_ptr<RouteAgent>()>& make_agent);

// "OUT_traces.csv" for "OUT.json" (the extension replaced).
std::filesystem::path TracesPathFor(const std::filesystem::path& json_path);

}  // namespace dronerl
