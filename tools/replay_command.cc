// `dronerl replay (--checkpoint FILE | --agent astar) --route N [--routes eval] [--compare]
//  --out flight.mp4|flight.gif`: one route flown again (the report's flight: same agent, same
// route, same noise seed, tools/route_traces.h), drawn as an animation by tools/replay.py
// (matplotlib; ffmpeg for .mp4, pillow for .gif): the town from above and from the side, the
// path growing, the range-sensor rays, the outcome. --compare flies the checkpoint's policy and
// the A* agent on the route, side by side.
//   flags -> world and agents -> trace CSV per agent + scene.json (town, route, sensors,
//   outcomes) in a data dir -> python3 tools/replay.py scene.json OUT
// The script is found beside the program (the build copies it into build/bin/), else in the
// source tree this program was built from; the interpreter is $PYTHON, else /usr/bin/python3
// (Debian's, which has python3-matplotlib), else python3 on PATH.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/agents/agent_factory.h"
#include "common/app/config.h"
#include "common/base/child_process.h"
#include "common/base/json.h"
#include "common/rl/checkpoint.h"
#include "common/rl/training_state.h"
#include "common/sim/env_factory.h"
#include "tools/commands.h"
#include "tools/flight_setup.h"
#include "tools/route_traces.h"
#include "tools/town_json.h"

#ifndef DRONERL_SOURCE_DIR
#define DRONERL_SOURCE_DIR ""
#endif

namespace dronerl {
namespace {

namespace fs = std::filesystem;

struct ReplayFlags : FlightFlags {
  std::string out, data_dir;
  int route = -1;
  bool compare = false;
  int fps = 25;
  int max_frames = 300;
};

// tools/replay.py: beside this program, else in the source tree it was built from.
fs::path ReplayScript() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::exists(self.parent_path() / "replay.py")) return self.parent_path() / "replay.py";
  fs::path source = fs::path(DRONERL_SOURCE_DIR) / "tools" / "replay.py";
  if (!std::string(DRONERL_SOURCE_DIR).empty() && fs::exists(source)) return source;
  throw std::runtime_error("replay: tools/replay.py is neither beside " + self.string() +
                           " nor in the source tree " + DRONERL_SOURCE_DIR);
}

// $PYTHON, else /usr/bin/python3, else python3 on PATH.
std::string Python() {
  if (const char* p = std::getenv("PYTHON"); p != nullptr && *p != '\0') return p;
  if (access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (size_t start = 0; start <= dirs.size();) {
      const size_t end = std::min(dirs.find(':', start), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "python3";
      if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  throw std::runtime_error("replay: no python3 found (set PYTHON)");
}

// A data dir of its own under the system's temp dir.
fs::path MakeTempDir() {
  std::string pattern = (fs::temp_directory_path() / "dronerl-replay-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("replay: cannot make a temp dir in " +
                             fs::temp_directory_path().string());
  return pattern;
}

// Removes the temp data dir however the command ends.
struct RemoveDirOnExit {
  fs::path dir;
  ~RemoveDirOnExit() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

Json FlightJson(const std::string& agent, const fs::path& trace, const RouteResult& r) {
  return Json{{"agent", agent},
              {"label", agent == "astar" ? "A*" : "A2C"},
              {"trace", trace.string()},
              {"outcome", ReportOutcomeName(r.outcome)},
              {"flight_time_s", Fixed(r.flight_time_s, 3)},
              {"path_length_m", Fixed(r.path_length_m, 3)},
              {"steps", r.steps}};
}

void RunReplay(const ReplayFlags& f) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path out = f.out;
  if (out.extension() != ".mp4" && out.extension() != ".gif")
    throw CLI::ValidationError("--out", "must end in .mp4 or .gif");
  if (f.compare && f.checkpoint.empty())
    throw CLI::ValidationError("--compare", "needs --checkpoint (the policy beside A*)");
  const bool astar_only = f.agent == "astar" && !f.compare;
  if (!astar_only && f.checkpoint.empty())
    throw CLI::ValidationError("--checkpoint", "the policy agent needs a checkpoint");

  // The world: --config, else the checkpoint's own, else the defaults (as `dronerl eval`).
  const FlightSetup setup = LoadFlightSetup("replay", f, /*flies_policy=*/!astar_only);
  const Config& config = setup.config;
  const std::shared_ptr<PolicySnapshot>& policy = setup.policy;
  const auto world = SharedWorld(config.env);
  const auto& routes = world->routes(f.routes);
  if (f.route < 0 || f.route >= static_cast<int>(routes.size()))
    throw CLI::ValidationError(
        "--route", "the " + f.routes + " set has routes 0 to " + std::to_string(routes.size() - 1));

  const bool own_dir = f.data_dir.empty();
  const fs::path dir = own_dir ? MakeTempDir() : fs::path(f.data_dir);
  const RemoveDirOnExit cleanup{own_dir ? dir : fs::path()};
  fs::create_directories(dir);
  std::vector<std::string> agents;
  if (f.compare) {
    agents = {"policy", "astar"};
  } else {
    agents = {f.agent};
  }
  Json flights = Json::array();
  const int ids[] = {f.route};
  for (const std::string& agent : agents) {
    const bool is_policy = agent == "policy";
    const fs::path trace = dir / ("trace_" + agent + ".csv");
    const auto results = WriteRouteTraces(
        trace, world, f.routes, ids,
        MakeAgentFactory(agent, *world, config.eval.astar, is_policy ? policy : nullptr,
                         is_policy && config.eval.sample_actions));
    spdlog::info("replay: route {} ({}), {}: {} after {} steps", f.route, f.routes, agent,
                 ReportOutcomeName(results[0].outcome), results[0].steps);
    flights.push_back(FlightJson(agent, trace, results[0]));
  }

  const Route& route = routes[f.route];
  const SensorOptions& sensors = config.env.sensors;
  Json sensor_list = Json::array();
  for (const RangeSensorOptions& s : sensors.range)
    sensor_list.push_back(Json{{"name", s.name}, {"direction", s.direction}});
  Json scene{{"town", TownJson(*world)},
             {"route", Json{{"set", f.routes},
                            {"id", f.route},
                            {"start", Vec3Json(route.start)},
                            {"target", Vec3Json(route.target)}}},
             {"target_radius_m", config.env.reward.target_radius_m},
             {"drone_radius_m", config.env.drone.radius_m},
             {"range_max_m", sensors.range_max_m},
             {"body_fixed", sensors.body_fixed},
             {"sensors", sensor_list},
             {"flights", flights}};
  const fs::path scene_path = dir / "scene.json";
  WriteFileAtomically(scene_path, JsonIndented(scene));

  ChildProcess draw({Python(), ReplayScript().string(), scene_path.string(), out.string(), "--fps",
                     std::to_string(f.fps), "--max-frames", std::to_string(f.max_frames)});
  const int rc = draw.Wait(-1).value_or(-1);
  if (rc != 0)
    throw std::runtime_error("replay: tools/replay.py failed (exit " + std::to_string(rc) +
                             "); see its message above");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("replay: {} ({} bytes) in {:.1f} s", out.string(), fs::file_size(out), wall);
}

}  // namespace

void AddReplayCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "replay",
      "draw one route's flight as an animation (.mp4 or .gif): from above, from the side");
  auto f = std::make_shared<ReplayFlags>();
  AddFlightFlags(cmd, f.get(), "agent to fly: policy (needs --checkpoint) or astar");
  cmd->add_option("--route", f->route, "the route's index in the set")
      ->required()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", f->out, "the animation: .mp4 (ffmpeg) or .gif (pillow)")->required();
  cmd->add_flag("--compare", f->compare, "fly the checkpoint's policy and A* side by side");
  cmd->add_option("--data-dir", f->data_dir,
                  "keep the trace CSVs and scene.json here (default: a temp dir, removed)");
  cmd->add_option("--fps", f->fps, "frames per second (default 25)")->check(CLI::Range(1, 60));
  cmd->add_option("--max-frames", f->max_frames,
                  "at most this many frames, the flight subsampled to fit (default 300)")
      ->check(CLI::Range(2, 3000));
  cmd->callback([=] {
    RunReplay(*f);
    *exit_code = 0;
  });
}

}  // namespace dronerl
