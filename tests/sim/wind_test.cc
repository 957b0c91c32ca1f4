// env.wind: still air flies exactly as before the wind existed, windy flights repeat by seed,
// a steady wind shifts a hovering drone by what its controller allows, and the gusts have the
// configured OU statistics.
#include "common/sim/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/sim/drone_env.h"
#include "tests/sim/env_yaml.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::ExactOptions;
using testing::SceneWorld;

const Route kHover{Eigen::Vector3d(0, 0, 8), Eigen::Vector3d(40, 0, 8)};

// What a seeded random flight of the default town ends with: its last position, the sum of
// every observation float and reward, its steps.
struct FlightEnd {
  Eigen::Vector3d position;
  double sum = 0;
  int steps = 0;
};

std::vector<FlightEnd> FlyRandomEpisodes(const EnvOptions& o) {
  const auto world = World::Build(o);
  DroneEnv env(world);
  std::vector<float> obs(env.observation_size());
  std::vector<FlightEnd> ends;
  uint64_t state = 12345;
  for (int episode = 0; episode < 3; ++episode) {
    env.Reset(episode, obs);
    FlightEnd end;
    for (int i = 0; i < 300; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const StepResult r = env.Step(static_cast<int>((state >> 33) % 6), obs);
      for (float f : obs) end.sum += f;
      end.sum += r.reward;
      ++end.steps;
      if (r.done()) break;
    }
    end.position = env.position();
    ends.push_back(end);
  }
  return ends;
}

EnvOptions SmallDefaultTown() {
  EnvOptions o;  // noise on
  o.routes.train_routes = 50;
  o.routes.eval_routes = 10;
  return o;
}

EnvOptions Windy() {
  EnvOptions o = SmallDefaultTown();
  o.wind.steady_mps = {1.0, 3.0, 0.0};
  o.wind.gust_sigma_mps = 1.5;
  o.wind.gust_vertical_sigma_mps = 0.5;
  o.wind.gust_correlation_s = 3.0;
  o.drone.drag_per_s = 0.3;
  return o;
}

// Recorded on the development machine by the code before env.wind existed (commit 809bd9a),
// same episodes and actions. The tolerance only allows for another compiler contracting
// multiply-adds differently; on one build the flights are bit-identical.
TEST(WindTest, StillAirFliesExactlyAsBeforeTheWind) {
  const FlightEnd before[] = {
      {Eigen::Vector3d(-10.007213454610596, -5.134613102161496, 16.727412563528212),
       9604.2636371667904, 68},
      {Eigen::Vector3d(36.316011032753693, -9.1770128415315124, 0.29979459579277096),
       29216.819408401585, 239},
      {Eigen::Vector3d(22.402552289497571, 17.151848328657628, 14.593364415104482),
       7094.9296310399368, 67},
  };
  const EnvOptions o = SmallDefaultTown();
  ASSERT_FALSE(o.wind.enabled());
  const std::vector<FlightEnd> now = FlyRandomEpisodes(o);
  ASSERT_EQ(now.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(now[i].steps, before[i].steps);
    EXPECT_NEAR((now[i].position - before[i].position).norm(), 0.0, 1e-9);
    EXPECT_NEAR(now[i].sum, before[i].sum, 1e-6);
  }
}

TEST(WindTest, WindyFlightsRepeatBySeedAndDifferFromStillAir) {
  const EnvOptions o = Windy();
  const auto world = World::Build(o);
  DroneEnv a(world), b(world);
  std::vector<float> oa(a.observation_size()), ob(b.observation_size());
  for (uint64_t episode : {0, 1, 2}) {
    a.Reset(episode, oa);
    b.Reset(episode, ob);
    for (int i = 0; i < 200; ++i) {
      const int action = static_cast<int>((episode + 7 * i) % 6);
      const StepResult ra = a.Step(action, oa), rb = b.Step(action, ob);
      ASSERT_EQ(0, std::memcmp(oa.data(), ob.data(), sizeof(float) * oa.size())) << i;
      ASSERT_EQ(a.wind().velocity(), b.wind().velocity());
      ASSERT_EQ(ra.reward, rb.reward);
      if (ra.done()) break;
    }
  }
  // Another episode seed blows another wind.
  a.Reset(1, oa);
  b.Reset(2, ob);
  EXPECT_NE(a.wind().gust(), b.wind().gust());
  // The same flight in still air ends elsewhere: the wind moves the drone.
  EnvOptions still = o;
  still.wind = WindOptions{};
  const std::vector<FlightEnd> windy = FlyRandomEpisodes(o), calm = FlyRandomEpisodes(still);
  EXPECT_GT((windy[0].position - calm[0].position).norm(), 0.1);
}

// Hovers (set-point zero) in a steady wind and returns the position and velocity at each second.
struct Hover {
  std::vector<Eigen::Vector3d> position, velocity;
};
Hover HoverInSteadyWind(const EnvOptions& o, int seconds) {
  DroneEnv env(SceneWorld({}, {kHover}, o));
  std::vector<float> obs(env.observation_size());
  env.Reset(kHover, 1, obs);
  Hover h;
  const int per_second = static_cast<int>(o.drone.control_hz);
  for (int s = 0; s < seconds; ++s) {
    for (int i = 0; i < per_second; ++i) {
      const StepResult r = env.StepVelocity(Eigen::Vector3d::Zero(), obs);
      EXPECT_FALSE(r.done()) << "second " << s;
      if (r.done()) return h;
    }
    h.position.push_back(env.position() - kHover.start);
    h.velocity.push_back(env.velocity());
  }
  return h;
}

EnvOptions SteadyWind() {
  EnvOptions o = ExactOptions();
  o.wind.steady_mps = {4.0, -2.0, 0.0};
  o.drone.drag_per_s = 0.3;
  o.episode.max_flight_s = 60.0;
  return o;
}

// The paper's P controller (no integral term) feeds forward the drag of the ground velocity
// only, so the wind's push drag * w balances the velocity error: v = drag * w / gain, a steady
// drift of 0.6 m/s downwind here, never more.
TEST(WindTest, ProportionalControlDriftsAtDragTimesWindOverGain) {
  const EnvOptions o = SteadyWind();
  const Hover h = HoverInSteadyWind(o, 15);
  ASSERT_EQ(h.velocity.size(), 15u);
  const Eigen::Vector3d w(4.0, -2.0, 0.0);
  const Eigen::Vector3d expected = o.drone.drag_per_s * w / o.drone.velocity_gain_per_s;
  EXPECT_NEAR((h.velocity.back() - expected).norm(), 0.0, 1e-3) << h.velocity.back().transpose();
  for (const auto& v : h.velocity) EXPECT_LE(v.norm(), expected.norm() * 1.05);
  EXPECT_GT(h.position.back().dot(w.normalized()), 8.0);  // it does drift: ~9.8 m in 15 s
}

// With integral action the controller learns the wind from the velocity error: the drone
// stops, held like a spring at drag * w / ki downwind of where it began, and stays there.
TEST(WindTest, IntegralControlHoldsTheDroneAtAFixedOffset) {
  EnvOptions o = SteadyWind();
  o.drone.velocity_integral_gain_per_s2 = 1.0;
  const Hover h = HoverInSteadyWind(o, 30);
  ASSERT_EQ(h.position.size(), 30u);
  const Eigen::Vector3d w(4.0, -2.0, 0.0);
  const Eigen::Vector3d offset = o.drone.drag_per_s * w / o.drone.velocity_integral_gain_per_s2;
  EXPECT_NEAR((h.position.back() - offset).norm(), 0.0, 0.01) << h.position.back().transpose();
  EXPECT_LT(h.velocity.back().norm(), 1e-3);
  for (const auto& p : h.position) EXPECT_LE(p.norm(), 1.2 * offset.norm());  // no overshoot
  // Without wind, the integral term changes nothing in a hover.
  EnvOptions calm = o;
  calm.wind = WindOptions{};
  EXPECT_EQ(HoverInSteadyWind(calm, 5).position.back(), Eigen::Vector3d::Zero());
}

TEST(WindTest, GustsHaveTheConfiguredMeanStdevAndCorrelationTime) {
  WindOptions o;
  o.steady_mps = {3.0, 0.0, -1.0};
  o.gust_sigma_mps = 2.0;
  o.gust_vertical_sigma_mps = 0.5;
  o.gust_correlation_s = 2.0;
  const double dt = 0.02;
  Wind wind(o, dt);
  wind.Reset(77);
  // 20,000 s of air, 10,000 correlation times: the mean's stdev is sigma * sqrt(2 tau / T),
  // 0.028 m/s horizontally; the stdev's relative error about sqrt(tau / T), 1.4%.
  const int n = 1000000;
  const int lag = static_cast<int>(o.gust_correlation_s / dt);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  double lagged = 0, previous_sum2 = 0;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = wind.Step();
    sum += v;
    sum2 += v.cwiseProduct(v);
    x[i] = wind.gust().x();
  }
  for (int i = lag; i < n; ++i) {
    lagged += x[i] * x[i - lag];
    previous_sum2 += x[i] * x[i];
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d stdev = (sum2 / n - mean.cwiseProduct(mean)).cwiseSqrt();
  EXPECT_NEAR(mean.x(), 3.0, 0.12);
  EXPECT_NEAR(mean.y(), 0.0, 0.12);
  EXPECT_NEAR(mean.z(), -1.0, 0.03);
  EXPECT_NEAR(stdev.x(), 2.0, 0.1);
  EXPECT_NEAR(stdev.y(), 2.0, 0.1);
  EXPECT_NEAR(stdev.z(), 0.5, 0.025);
  EXPECT_NEAR(lagged / previous_sum2, std::exp(-1.0), 0.03);  // autocorrelation at lag tau
  // The same seed blows the same air; the stationary start holds the stdev from step one.
  Wind a(o, dt), b(o, dt);
  a.Reset(5);
  b.Reset(5);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Step(), b.Step());
  double first2 = 0;
  for (uint64_t seed = 0; seed < 4000; ++seed) {
    a.Reset(seed);
    first2 += a.gust().x() * a.gust().x();
  }
  EXPECT_NEAR(std::sqrt(first2 / 4000), 2.0, 0.1);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    testing::EnvFromYaml(yaml, "windy.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(WindTest, BadWindIsRefusedAtLoadNamingTheKey) {
  EXPECT_NE(ErrorOf("env:\n  wind:\n    steady_mps: [1, 2]\n").find("env.wind.steady_mps = [1, 2]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("env:\n  wind:\n    steady_mps: 3\n").find("list of numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf("env:\n  wind:\n    gust_sigma_mps: -1\n").find(">= 0"), std::string::npos);
  EXPECT_NE(ErrorOf("env:\n  wind:\n    gust_correlation_s: 0\n").find("> 0"), std::string::npos);
  const std::string no_drag =
      ErrorOf("env:\n  drone:\n    drag_per_s: 0\n  wind:\n    gust_sigma_mps: 1\n");
  EXPECT_NE(no_drag.find("env.drone.drag_per_s = 0"), std::string::npos) << no_drag;
  EXPECT_NE(no_drag.find("wind"), std::string::npos) << no_drag;
  EXPECT_EQ(ErrorOf("env:\n  wind:\n    steady_mps: [0.5, -2, 0]\n"), "");
  const EnvOptions windy =
      testing::EnvFromFile(std::string(DRONERL_SOURCE_DIR) + "/configs/windy.yaml");
  EXPECT_TRUE(windy.wind.enabled());
}

}  // namespace
}  // namespace dronerl
