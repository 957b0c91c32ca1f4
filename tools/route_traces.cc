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
    const std::filesystem::path& path, const std::shared_ptr<const World>& world,
    const std::string& set, std::span<const int> ids,
    const std::function<std::unique_ptr<RouteAgent>()>& make_agent) {
  DroneEnv env(world);
  auto agent = make_agent();
  const std::vector<Eigen::Vector3d>* trajectory = nullptr;
  const std::vector<FlightReadings>* readings = nullptr;
  if (auto* p = dynamic_cast<PolicyAgent*>(agent.get())) {
    p->set_record_trajectory(true);
    trajectory = &p->trajectory();
    readings = &p->readings();
  } else if (auto* a = dynamic_cast<AStarAgent*>(agent.get())) {
    a->set_record_trajectory(true);
    trajectory = &a->trajectory();
    readings = &a->readings();
  } else {
    throw std::invalid_argument("traces: this agent cannot record its flight");
  }
  const auto& routes = world->routes(set);
  std::ostringstream csv;
  csv << "route,t_s,x,y,z,roll,pitch,yaw";
  for (const RangeSensorOptions& sensor : world->options().sensors.range)
    csv << ",range_" << sensor.name;
  csv << "\n";
  csv.precision(6);
  std::vector<RouteResult> results;
  for (int id : ids) {
    const Route& route = routes.at(id);
    RouteResult r = agent->Fly(env, route, RouteNoiseSeed(set, id));
    r.route = id;
    results.push_back(r);
    // Row 0 is the start (readings()[0]); row i + 1 follows control step i.
    auto write_readings = [&](const FlightReadings& f) {
      csv << "," << f.roll_rad << "," << f.pitch_rad << "," << f.yaw_rad;
      for (float range : f.ranges_m) csv << "," << range;
      csv << "\n";
    };
    csv << id << ",0," << route.start.x() << "," << route.start.y() << "," << route.start.z();
    write_readings(readings->at(0));
    const double dt = env.control_dt_s();
    for (size_t i = 0; i < trajectory->size(); ++i) {
      const Eigen::Vector3d& p = (*trajectory)[i];
      csv << id << "," << dt * static_cast<double>(i + 1) << "," << p.x() << "," << p.y() << ","
          << p.z();
      write_readings(readings->at(i + 1));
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
