// WriteRouteTraces: one DroneEnv, the agent's trajectory recording, a CSV written atomically.
#include "tools/route_traces.h"

#include <sstream>
#include <stdexcept>

#include "common/agents/astar_agent.h"
#include "common/agents/policy_agent.h"
#include "common/rl/checkpoint.h"
#include "common/sim/drone_env.h"

namespace dronerl {

std::vector<RouteResult> WriteRouteTraces(
    const std::filesystem::path& path, std::shared_ptr<const World> world, const std::string& set,
    std::span<const int> ids, const std::function<std::unique_ptr<RouteAgent>()>& make_agent) {
  DroneEnv env(world);
  auto agent = make_agent();
  const std::vector<Eigen::Vector3d>* trajectory = nullptr;
  if (auto* p = dynamic_cast<PolicyAgent*>(agent.get())) {
    p->set_record_trajectory(true);
    trajectory = &p->trajectory();
  } else if (auto* a = dynamic_cast<AStarAgent*>(agent.get())) {
    a->set_record_trajectory(true);
    trajectory = &a->trajectory();
  } else {
    throw std::invalid_argument("traces: this agent cannot record its flight");
  }
  const auto& routes = world->routes(set);
  std::ostringstream csv;
  csv << "route,t_s,x,y,z\n";
  csv.precision(6);
  std::vector<RouteResult> results;
  for (int id : ids) {
    const Route& route = routes.at(id);
    RouteResult r = agent->Fly(env, route, RouteNoiseSeed(set, id));
    r.route = id;
    results.push_back(r);
    csv << id << ",0," << route.start.x() << "," << route.start.y() << "," << route.start.z()
        << "\n";
    const double dt = env.control_dt_s();
    for (size_t i = 0; i < trajectory->size(); ++i) {
      const Eigen::Vector3d& p = (*trajectory)[i];
      csv << id << "," << dt * static_cast<double>(i + 1) << "," << p.x() << "," << p.y() << ","
          << p.z() << "\n";
    }
  }
  WriteFileAtomically(path, csv.str());
  return results;
}

std::filesystem::path TracesPathFor(const std::filesystem::path& json_path) {
  std::filesystem::path out = json_path;
  out.replace_extension();
  out += "_traces.csv";
  return out;
}

}  // namespace dronerl
