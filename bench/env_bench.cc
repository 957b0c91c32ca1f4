// The env benchmark's two loops. Both draw actions from the same cheap generator and restart
// from training routes, so they do the same physics steps, ray casts and contact queries.
#include "bench/env_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/drone_dynamics.h"
#include "common/sim/drone_env.h"
#include "common/sim/lidar.h"
#include "common/sim/range_sensor.h"
#include "common/sim/world.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

// xorshift64*: cheap and the same in both loops.
struct Rng {
  uint64_t s = 0x2545f4914f6cdd1dULL;
  uint64_t Next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 0x2545f4914f6cdd1dULL;
  }
};

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The raw loop: what DroneEnv::Step does in Bullet and in the dynamics, with no env logic.
class RawLoop {
 public:
  explicit RawLoop(const World& world)
      : world_(world),
        options_(world.options()),
        collision_(world.town()),
        drone_(options_.drone),
        range_(RangeSensorSuite(options_.sensors)),
        max_steps_(
            static_cast<long long>(options_.episode.max_flight_s * options_.drone.control_hz)) {
    Restart();
  }

  void Step() {
    drone_.ApplyAction(static_cast<int>(rng_.Next() % kDroneActionCount));
    bool ended = false;
    for (int i = 0; i < options_.drone.physics_steps_per_control && !ended; ++i) {
      drone_.PhysicsStep();
      const Eigen::Vector3d& p = drone_.state().position;
      ended = collision_.SphereContact(p, options_.drone.radius_m).kind != ContactKind::kNone ||
              !world_.town().limits.Contains(p);
    }
    // The suite's rays, along the same attitude-dependent directions as the env's.
    const DroneState& s = drone_.state();
    const double range = options_.sensors.range_max_m;
    for (const RangeSensor& sensor : range_)
      sink_ +=
          collision_.RayCast(s.position, s.position + range * sensor.DirectionWorld(s)).has_value();
    if (ended || ++steps_in_episode_ >= max_steps_) Restart();
  }

  int sink() const { return sink_; }

 private:
  void Restart() {
    const auto& train = world_.train_routes();
    drone_.Reset(train[rng_.Next() % train.size()].start);
    steps_in_episode_ = 0;
  }

  const World& world_;
  const EnvOptions& options_;
  CollisionWorld collision_;
  DroneDynamics drone_;
  std::vector<RangeSensor> range_;  // the suite (and depth grid), only for their ray directions
  Rng rng_;
  long long max_steps_;
  long long steps_in_episode_ = 0;
  int sink_ = 0;  // keeps the ray casts observable
};

}  // namespace

EnvBenchResult RunEnvBench(const EnvOptions& options, double seconds) {
  const auto world = World::Build(options);
  DroneEnv env(world);
  RawLoop raw(*world);
  Rng rng;
  std::vector<float> obs(env.observation_size());
  uint64_t episode = 0;
  env.Reset(episode++, obs);

  EnvBenchResult result;
  // Short slices alternate env, raw; the medians of the slice times resist the other
  // processes of a shared machine (a preempted slice is an outlier, not a bias).
  constexpr int kSlice = 500;
  std::vector<double> env_times, raw_times;
  const auto start = Clock::now();
  while (Seconds(start, Clock::now()) < seconds) {
    auto t0 = Clock::now();
    for (int i = 0; i < kSlice; ++i) {
      if (env.Step(static_cast<int>(rng.Next() % kDroneActionCount), obs).done()) {
        env.Reset(episode++, obs);
        ++result.episodes;
      }
    }
    auto t1 = Clock::now();
    for (int i = 0; i < kSlice; ++i) raw.Step();
    auto t2 = Clock::now();
    env_times.push_back(Seconds(t0, t1));
    raw_times.push_back(Seconds(t1, t2));
    result.env_steps += kSlice;
    result.raw_steps += kSlice;
  }
  result.seconds = Seconds(start, Clock::now());
  result.steps_per_sec = kSlice / Median(env_times);
  result.raw_bullet_steps_per_sec = kSlice / Median(raw_times);
  result.env_cost_ratio = result.raw_bullet_steps_per_sec / result.steps_per_sec;
  double env_total = 0, raw_total = 0;
  for (double t : env_times) env_total += t;
  for (double t : raw_times) raw_total += t;
  result.steps_per_sec_wall = result.env_steps / env_total;
  result.raw_steps_per_sec_wall = result.raw_steps / raw_total;
  result.physics_steps_per_control_step = options.drone.physics_steps_per_control;
  result.rays_per_step =
      static_cast<int>(options.sensors.range.size()) + options.sensors.depth.rays();

  // Flights through the town: the velocity set-point points at the target.
  {
    DroneEnv flyer(world);
    const auto& eval = world->eval_routes();
    size_t next_route = 0;
    flyer.Reset(eval[next_route++ % eval.size()], 1, obs);
    std::vector<double> times;
    for (int slice = 0; slice < 41; ++slice) {
      const auto t0 = Clock::now();
      for (int i = 0; i < kSlice; ++i) {
        const Eigen::Vector3d towards(obs[kObsDx], obs[kObsDy], obs[kObsDz]);
        if (flyer.StepVelocity(towards, obs).done()) {
          flyer.Reset(eval[next_route % eval.size()], next_route, obs);
          ++next_route;
        }
      }
      times.push_back(Seconds(t0, Clock::now()));
    }
    result.town_flight_steps_per_sec = kSlice / Median(times);
  }

  // LiDAR: scans from the middles of training routes (inside the town), timed in batches;
  // the median batch, as above.
  Lidar lidar(options.sensors);
  LidarScan scan;
  CollisionWorld& collision = env.collision_world();
  constexpr int kBatches = 31, kScansPerBatch = 8;
  std::vector<double> batch_times;
  for (int b = 0; b < kBatches; ++b) {
    const auto l0 = Clock::now();
    for (int i = 0; i < kScansPerBatch; ++i) {
      const auto& train = world->train_routes();
      const Route& r = train[(b * kScansPerBatch + i) % train.size()];
      lidar.Scan(collision, 0.5 * (r.start + r.target), &scan);
    }
    batch_times.push_back(Seconds(l0, Clock::now()));
  }
  result.lidar_scan_us = 1e6 * Median(batch_times) / kScansPerBatch;
  result.lidar_rays = lidar.rays();

  std::vector<double> build_times;
  for (int i = 0; i < 21; ++i) {
    const auto b0 = Clock::now();
    CollisionWorld built(world->town());
    build_times.push_back(Seconds(b0, Clock::now()));
  }
  result.collision_world_build_us = 1e6 * Median(build_times);
  if (raw.sink() < 0) std::printf("unreachable\n");
  return result;
}

std::string ToJson(const EnvBenchResult& r) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "{\"bench\": \"env\", \"steps_per_sec\": %.0f, \"raw_bullet_steps_per_sec\": %.0f, "
                "\"env_cost_ratio\": %.4f, \"steps_per_sec_wall\": %.0f, "
                "\"raw_steps_per_sec_wall\": %.0f, \"town_flight_steps_per_sec\": %.0f, "
                "\"physics_steps_per_control_step\": %d, "
                "\"rays_per_step\": %d, \"lidar_scan_us\": %.2f, \"lidar_rays\": %d, "
                "\"collision_world_build_us\": %.1f, "
                "\"env_steps\": %lld, \"raw_steps\": %lld, \"episodes\": %lld, "
                "\"seconds\": %.3f}",
                r.steps_per_sec, r.raw_bullet_steps_per_sec, r.env_cost_ratio, r.steps_per_sec_wall,
                r.raw_steps_per_sec_wall, r.town_flight_steps_per_sec,
                r.physics_steps_per_control_step, r.rays_per_step, r.lidar_scan_us, r.lidar_rays,
                r.collision_world_build_us, r.env_steps, r.raw_steps, r.episodes, r.seconds);
  return buf;
}

}  // namespace dronerl
