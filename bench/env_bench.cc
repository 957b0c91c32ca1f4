// The env benchmark's two loops. Both draw actions from the same cheap generator and restart
// from training routes, so they do the same physics steps, ray casts and contact queries.
#include "bench/env_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "common/base/build_info.h"
#include "common/base/json.h"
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
    const RangeSensor::Attitude attitude = RangeSensor::Attitude::Of(s);
    for (const RangeSensor& sensor : range_)
      sink_ += sensor.ExactDistance(collision_, s.position, sensor.DirectionWorld(attitude)) > 0;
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
  std::vector<RangeSensor> range_;  // the suite (and depth grid): their rays, no noise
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
  // The static town (the same town without env.town.moving) beside a moving one.
  const bool moving = !world->town().moving.empty();
  EnvOptions static_options = options;
  static_options.town.moving.count = 0;
  const auto static_world = moving ? World::Build(static_options) : nullptr;
  std::optional<DroneEnv> static_env;
  Rng static_rng;
  uint64_t static_episode = 0;
  if (moving) {
    static_env.emplace(static_world);
    static_env->Reset(static_episode++, obs);
  }

  EnvBenchResult result;
  // Short slices alternate env, raw; the medians of the slice times resist the other
  // processes of a shared machine (a preempted slice is an outlier, not a bias).
  constexpr int kSlice = 500;
  std::vector<double> env_times, raw_times, static_times;
  const auto start = Clock::now();
  while (Seconds(start, Clock::now()) < seconds) {
    if (moving) {
      const auto s0 = Clock::now();
      for (int i = 0; i < kSlice; ++i) {
        if (static_env->Step(static_cast<int>(static_rng.Next() % kDroneActionCount), obs).done())
          static_env->Reset(static_episode++, obs);
      }
      static_times.push_back(Seconds(s0, Clock::now()));
    }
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
  if (moving) {
    result.moving_obstacles = static_cast<int>(world->town().moving.size());
    result.static_town_steps_per_sec = kSlice / Median(static_times);
    result.moving_cost_ratio = result.static_town_steps_per_sec / result.steps_per_sec;
    result.moving_updates_per_step =
        static_cast<double>(env.collision_world().moving_updates()) / result.env_steps;
  }

  // Flights through the town: the velocity set-point points at the target. With moving
  // obstacles, the static town's flights take turns with them slice by slice.
  {
    struct Flyer {
      explicit Flyer(std::shared_ptr<const World> w) : env(std::move(w)) {}
      DroneEnv env;
      size_t next_route = 0;
      std::vector<double> times;
    };
    std::deque<Flyer> flyers;  // DroneEnv is not moved: it stays where it is built
    flyers.emplace_back(world);
    if (moving) flyers.emplace_back(static_world);
    for (Flyer& f : flyers) {
      const auto& eval = f.env.world().eval_routes();
      f.env.Reset(eval[f.next_route++ % eval.size()], 1, obs);
    }
    std::vector<float> flyer_obs(flyers.size() * obs.size());
    for (size_t k = 0; k < flyers.size(); ++k)
      std::copy(obs.begin(), obs.end(), flyer_obs.begin() + k * obs.size());
    for (int slice = 0; slice < 41; ++slice) {
      for (size_t k = 0; k < flyers.size(); ++k) {
        Flyer& f = flyers[k];
        std::span<float> o(flyer_obs.data() + k * obs.size(), obs.size());
        const auto t0 = Clock::now();
        for (int i = 0; i < kSlice; ++i) {
          const Eigen::Vector3d towards(o[kObsDx], o[kObsDy], o[kObsDz]);
          if (f.env.StepVelocity(towards, o).done()) {
            const auto& eval = f.env.world().eval_routes();
            f.env.Reset(eval[f.next_route % eval.size()], f.next_route, o);
            ++f.next_route;
          }
        }
        f.times.push_back(Seconds(t0, Clock::now()));
      }
    }
    result.town_flight_steps_per_sec = kSlice / Median(flyers[0].times);
    if (moving) {
      result.static_town_flight_steps_per_sec = kSlice / Median(flyers[1].times);
      result.moving_flight_cost_ratio =
          result.static_town_flight_steps_per_sec / result.town_flight_steps_per_sec;
    }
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

  // Ray casts, Bullet against exact, on the same rays.
  {
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
    const auto& train = world->train_routes();
    for (int i = 0; i < 1024; ++i) {
      const Route& r = train[static_cast<size_t>(i) * 7919 % train.size()];
      const Eigen::Vector3d from = 0.5 * (r.start + r.target);
      const double az = 2.399963 * i, el = 0.2618 * ((i % 9) / 4.0 - 1.0);  // golden angle
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      rays.emplace_back(from, from + options.sensors.range_max_m * d);
    }
    std::vector<double> bullet_times, exact_times;
    int hits = 0;
    for (int b = 0; b < 21; ++b) {
      const auto r0 = Clock::now();
      for (const auto& [from, to] : rays) hits += collision.RayCast(from, to).has_value();
      const auto r1 = Clock::now();
      for (const auto& [from, to] : rays) hits += collision.RayCastExact(from, to).has_value();
      bullet_times.push_back(Seconds(r0, r1));
      exact_times.push_back(Seconds(r1, Clock::now()));
    }
    result.bullet_ray_ns = 1e9 * Median(bullet_times) / rays.size();
    result.exact_ray_ns = 1e9 * Median(exact_times) / rays.size();
    result.exact_ray_speedup = result.bullet_ray_ns / result.exact_ray_ns;
    if (hits < 0) std::printf("unreachable\n");
  }
  if (raw.sink() < 0) std::printf("unreachable\n");
  return result;
}

std::string ToJson(const EnvBenchResult& r) {
  return JsonLine(
      Json{{"bench", "env"},
           {"build", std::string(BuildLine())},
           {"steps_per_sec", Fixed(r.steps_per_sec, 0)},
           {"raw_bullet_steps_per_sec", Fixed(r.raw_bullet_steps_per_sec, 0)},
           {"env_cost_ratio", Fixed(r.env_cost_ratio, 4)},
           {"steps_per_sec_wall", Fixed(r.steps_per_sec_wall, 0)},
           {"raw_steps_per_sec_wall", Fixed(r.raw_steps_per_sec_wall, 0)},
           {"town_flight_steps_per_sec", Fixed(r.town_flight_steps_per_sec, 0)},
           {"physics_steps_per_control_step", r.physics_steps_per_control_step},
           {"rays_per_step", r.rays_per_step},
           {"lidar_scan_us", Fixed(r.lidar_scan_us, 2)},
           {"lidar_rays", r.lidar_rays},
           {"collision_world_build_us", Fixed(r.collision_world_build_us, 1)},
           {"bullet_ray_ns", Fixed(r.bullet_ray_ns, 1)},
           {"exact_ray_ns", Fixed(r.exact_ray_ns, 1)},
           {"exact_ray_speedup", Fixed(r.exact_ray_speedup, 3)},
           {"moving_obstacles", r.moving_obstacles},
           {"static_town_steps_per_sec", Fixed(r.static_town_steps_per_sec, 0)},
           {"moving_cost_ratio", Fixed(r.moving_cost_ratio, 4)},
           {"moving_updates_per_step", Fixed(r.moving_updates_per_step, 3)},
           {"static_town_flight_steps_per_sec", Fixed(r.static_town_flight_steps_per_sec, 0)},
           {"moving_flight_cost_ratio", Fixed(r.moving_flight_cost_ratio, 4)},
           {"env_steps", r.env_steps},
           {"raw_steps", r.raw_steps},
           {"episodes", r.episodes},
           {"seconds", Fixed(r.seconds, 3)}});
}

}  // namespace dronerl
