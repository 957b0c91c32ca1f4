// The env benchmark's two loops. Both draw actions from the same cheap generator and restart
// from training routes, so they do the same physics steps, ray casts and contact queries.
#include "bench/env_bench.h"

#include <chrono>
#include <cstdio>
#include <vector>

#include "common/collision_world.h"
#include "common/drone_dynamics.h"
#include "common/drone_env.h"
#include "common/lidar.h"
#include "common/range_sensor.h"
#include "common/world.h"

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
    const Eigen::Vector3d& p = drone_.state().position;
    const double range = options_.sensors.range_max_m;
    sink_ += collision_.RayCast(p, p + range * Eigen::Vector3d::UnitX()).has_value();
    sink_ += collision_.RayCast(p, p - range * Eigen::Vector3d::UnitZ()).has_value();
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
  double env_s = 0, raw_s = 0;
  constexpr int kSlice = 2000;  // steps per slice; slices alternate env, raw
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
    env_s += Seconds(t0, t1);
    raw_s += Seconds(t1, t2);
    result.env_steps += kSlice;
    result.raw_steps += kSlice;
  }
  result.seconds = env_s + raw_s;
  result.steps_per_sec = result.env_steps / env_s;
  result.raw_bullet_steps_per_sec = result.raw_steps / raw_s;
  result.env_cost_ratio = result.raw_bullet_steps_per_sec / result.steps_per_sec;
  result.physics_steps_per_control_step = options.drone.physics_steps_per_control;
  result.rays_per_step = 2;

  // LiDAR: the mean of many scans from route starts spread over the town's middle.
  Lidar lidar(options.sensors);
  LidarScan scan;
  CollisionWorld& collision = env.collision_world();
  const int scans = 200;
  const auto l0 = Clock::now();
  for (int i = 0; i < scans; ++i) {
    const Route& r = world->train_routes()[i % world->train_routes().size()];
    lidar.Scan(collision, 0.5 * (r.start + r.target), &scan);
  }
  result.lidar_scan_us = 1e6 * Seconds(l0, Clock::now()) / scans;
  result.lidar_rays = lidar.rays();
  if (raw.sink() < 0) std::printf("unreachable\n");
  return result;
}

std::string ToJson(const EnvBenchResult& r) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "{\"bench\": \"env\", \"steps_per_sec\": %.0f, \"raw_bullet_steps_per_sec\": %.0f, "
                "\"env_cost_ratio\": %.4f, \"physics_steps_per_control_step\": %d, "
                "\"rays_per_step\": %d, \"lidar_scan_us\": %.2f, \"lidar_rays\": %d, "
                "\"env_steps\": %lld, \"raw_steps\": %lld, \"episodes\": %lld, "
                "\"seconds\": %.3f}",
                r.steps_per_sec, r.raw_bullet_steps_per_sec, r.env_cost_ratio,
                r.physics_steps_per_control_step, r.rays_per_step, r.lidar_scan_us, r.lidar_rays,
                r.env_steps, r.raw_steps, r.episodes, r.seconds);
  return buf;
}

}  // namespace dronerl
