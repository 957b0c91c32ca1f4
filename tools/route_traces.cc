// WriteRouteTraces: one DroneEnv (or one swarm), the agents' trajectory recordings, a CSV
// written atomically.
#include "tools/route_traces.h"

#include <sstream>
#include <stdexcept>

#include "common/agents/astar_agent.h"
#include "common/agents/policy_agent.h"
#include "common/agents/swarm_flight.h"
#include "common/rl/checkpoint.h"
#include "common/sim/drone_env.h"

namespace dronerl {

namespace {

// An agent that records its flights, and where it keeps them.
struct Recording {
  std::unique_ptr<RouteAgent> agent;
  const std::vector<Eigen::Vector3d>* trajectory = nullptr;
  const std::vector<FlightReadings>* readings = nullptr;
};

Recording Recorder(std::unique_ptr<RouteAgent> agent) {
  Recording r;
  if (auto* p = dynamic_cast<PolicyAgent*>(agent.get())) {
    p->set_record_trajectory(true);
    r.trajectory = &p->trajectory();
    r.readings = &p->readings();
  } else if (auto* a = dynamic_cast<AStarAgent*>(agent.get())) {
    a->set_record_trajectory(true);
    r.trajectory = &a->trajectory();
    r.readings = &a->readings();
  } else {
    throw std::invalid_argument("traces: this agent cannot record its flight");
  }
  r.agent = std::move(agent);
  return r;
}

// One flight's rows: row 0 is the start (readings()[0]); row i + 1 follows control step i.
void WriteFlight(std::ostringstream& csv, int id, const Eigen::Vector3d& start, double dt,
                 const Recording& r) {
  auto write_readings = [&](const FlightReadings& f) {
    csv << "," << f.roll_rad << "," << f.pitch_rad << "," << f.yaw_rad;
    for (float range : f.ranges_m) csv << "," << range;
    csv << "\n";
  };
  csv << id << ",0," << start.x() << "," << start.y() << "," << start.z();
  write_readings(r.readings->at(0));
  for (size_t i = 0; i < r.trajectory->size(); ++i) {
    const Eigen::Vector3d& p = (*r.trajectory)[i];
    csv << id << "," << dt * static_cast<double>(i + 1) << "," << p.x() << "," << p.y() << ","
        << p.z();
    write_readings(r.readings->at(i + 1));
  }
}

}  // namespace

std::vector<RouteResult> WriteRouteTraces(
    const std::filesystem::path& path, const std::shared_ptr<const World>& world,
    const std::string& set, std::span<const int> ids,
    const std::function<std::unique_ptr<RouteAgent>()>& make_agent) {
  const auto& routes = world->routes(set);
  std::ostringstream csv;
  csv << "route,t_s,x,y,z,roll,pitch,yaw";
  for (const RangeSensorOptions& sensor : world->options().sensors.range)
    csv << ",range_" << sensor.name;
  csv << "\n";
  csv.precision(6);
  const double dt = 1.0 / world->options().drone.control_hz;
  std::vector<RouteResult> results;
  const int drones = world->options().swarm.drones;
  if (drones == 1) {
    DroneEnv env(world);
    const Recording recording = Recorder(make_agent());
    for (int id : ids) {
      const Route& route = routes.at(id);
      RouteResult r = recording.agent->Fly(env, route, RouteNoiseSeed(set, id));
      r.route = id;
      results.push_back(r);
      WriteFlight(csv, id, route.start, dt, recording);
    }
  } else {  // a swarm: each group flown together, one trace per drone (its route)
    SwarmEnv swarm(world);
    const SwarmRouteSeparator separator(*world);
    std::vector<Recording> recordings;
    std::vector<RouteAgent*> agents;
    for (int k = 0; k < drones; ++k) {
      recordings.push_back(Recorder(make_agent()));
      agents.push_back(recordings.back().agent.get());
    }
    for (size_t begin = 0, end = 0; begin < ids.size(); begin = end) {
      const int group = SwarmGroupOf(ids[begin], drones);
      std::vector<Route> members;
      std::vector<uint64_t> seeds;
      for (end = begin; end < ids.size() && SwarmGroupOf(ids[end], drones) == group; ++end) {
        members.push_back(routes.at(ids[end]));
        seeds.push_back(RouteNoiseSeed(set, ids[end]));
      }
      const std::vector<Route> flown = separator.Separate(members, static_cast<uint64_t>(group));
      const std::vector<RouteResult> r =
          FlySwarm(swarm, flown, seeds, std::span<RouteAgent* const>(agents.data(), end - begin));
      for (size_t m = 0; m < r.size(); ++m) {
        results.push_back(r[m]);
        results.back().route = ids[begin + m];
        WriteFlight(csv, ids[begin + m], flown[m].start, dt, recordings[m]);
      }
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
