// `dronerl export --format c` end to end: a real training run's checkpoint is exported by the
// real program, compiled by gcc -std=c99 -Wall -Wextra -Werror -O2, loaded with dlopen, and
// held to the C++ policy: the same greedy action on >= 100,000 observations recorded from
// real flights, logits within 1e-5 relative (in fact bit-identical), and the same outcome,
// steps and flight time on 200 evaluation routes flown with the C policy in the loop.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"
#include "common/app/config.h"
#include "common/rl/checkpoint.h"
#include "common/sim/env_factory.h"
#include "learner/serial_trainer.h"

namespace dronerl {
namespace {

namespace fs = std::filesystem;
using ActFn = int (*)(const float*);
using LogitsFn = int (*)(const float*, float*);

struct ExportedPolicy {
  void* library = nullptr;
  ActFn act = nullptr;
  LogitsFn logits = nullptr;
};

int RunQuietly(const std::string& command) {
  return std::system((command + " > /dev/null 2>&1").c_str());
}

// C++ greedy action and logits of raw `obs`, as PolicyAgent computes them.
int CppAct(const PolicySnapshot& p, const float* obs, std::vector<float>* logits) {
  std::vector<float> raw(obs, obs + kDroneObservationSize), norm(kDroneObservationSize);
  p.norm.Normalize(raw, norm);
  MatrixRM out;
  p.net.Logits(Eigen::Map<const MatrixRM>(norm.data(), 1, kDroneObservationSize), &out);
  logits->assign(out.data(), out.data() + out.size());
  return GreedyAction(*logits);
}

class CPolicyAgent : public RouteAgent {
 public:
  explicit CPolicyAgent(ActFn act) : act_(act) {}
  void Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) override {
    if (obs.size() != static_cast<size_t>(kDroneObservationSize))
      throw std::invalid_argument("the C policy takes the default drone's observation");
  }
  DroneCommand Decide(DroneEnv& env, std::span<const float> obs) override {
    return DroneCommand::Action(act_(obs.data()));
  }
  RouteResult Finish(DroneEnv& env) override {
    const EpisodeSummary s = env.summary();
    RouteResult r;
    r.outcome = s.outcome;
    r.flight_time_s = s.sim_time_s;
    r.path_length_m = s.path_length_m;
    r.steps = s.steps;
    r.episode_return = s.episode_return;
    return r;
  }

 private:
  ActFn act_;
};

class ExportCTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("dronerl-export-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    // The default network (128x128), briefly trained so its actions vary with the state.
    const Config config = LoadConfig(std::string(DRONERL_SOURCE_DIR) + "/configs/smoke.yaml",
                                     {"network.hidden=[128, 128]", "train.total_env_steps=12000"});
    checkpoint_ = RunSerialTraining(config, {(dir_ / "run").string(), false}).last_checkpoint;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static std::string checkpoint_;
};
fs::path ExportCTest::dir_;
std::string ExportCTest::checkpoint_;

// A NaN or an infinity in the observation has no action: both entry points return -1, and
// the logits are left as they were (before, a NaN observation gave action 0 silently).
TEST_F(ExportCTest, ANonFiniteObservationIsAnErrorAtEveryEntryPoint) {
  const fs::path out = dir_ / "c-nan";
  ASSERT_EQ(RunQuietly(std::string(DRONERL_BIN_DIR) + "/dronerl export --checkpoint " +
                       checkpoint_ + " --format c --out " + out.string()),
            0);
  ASSERT_EQ(
      RunQuietly("gcc -std=c99 -Wall -Wextra -Werror -O2 -fPIC -shared " +
                 (out / "policy.c").string() + " -o " + (out / "libpolicy.so").string() + " -lm"),
      0);
  void* library = dlopen((out / "libpolicy.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(library, nullptr) << dlerror();
  auto c_act = reinterpret_cast<ActFn>(dlsym(library, "dronerl_policy_act"));
  auto c_logits = reinterpret_cast<LogitsFn>(dlsym(library, "dronerl_policy_logits"));
  ASSERT_TRUE(c_act && c_logits);
  std::vector<float> obs(kDroneObservationSize, 0.5f), logits(kDroneActionCount, 7.0f);
  const int action = c_act(obs.data());
  EXPECT_GE(action, 0);
  EXPECT_LT(action, kDroneActionCount);
  EXPECT_EQ(c_logits(obs.data(), logits.data()), 0);
  for (float bad : {std::nanf(""), INFINITY, -INFINITY}) {
    for (int at : {0, kDroneObservationSize - 1}) {
      std::vector<float> broken = obs;
      broken[at] = bad;
      std::vector<float> untouched(kDroneActionCount, 7.0f);
      EXPECT_EQ(c_act(broken.data()), -1) << bad << " at " << at;
      EXPECT_EQ(c_logits(broken.data(), untouched.data()), -1) << bad << " at " << at;
      EXPECT_EQ(untouched, std::vector<float>(kDroneActionCount, 7.0f));
    }
  }
  dlclose(library);
}

TEST_F(ExportCTest, CompiledCPolicyMatchesTheCppPolicy) {
  const fs::path out = dir_ / "c";
  ASSERT_EQ(RunQuietly(std::string(DRONERL_BIN_DIR) + "/dronerl export --checkpoint " +
                       checkpoint_ + " --format c --out " + out.string()),
            0);
  ASSERT_TRUE(fs::exists(out / "policy.h") && fs::exists(out / "policy.c"));
  std::stringstream header;
  header << std::ifstream(out / "policy.h").rdbuf();
  EXPECT_NE(header.str().find("Flash: "), std::string::npos);
  EXPECT_NE(header.str().find("flops"), std::string::npos);
  // Only <math.h> and its own header; no allocation.
  std::stringstream source;
  source << std::ifstream(out / "policy.c").rdbuf();
  EXPECT_EQ(source.str().find("malloc"), std::string::npos);
  std::string includes;
  for (std::string line; std::getline(source, line);)
    if (line.rfind("#include", 0) == 0) includes += line + "\n";
  EXPECT_EQ(includes, "#include \"policy.h\"\n#include <math.h>\n");

  const std::string flags = "gcc -std=c99 -Wall -Wextra -Werror -O2 ";
  ASSERT_EQ(RunQuietly(flags + "-c " + (out / "policy.c").string() + " -o " +
                       (out / "policy.o").string()),
            0)
      << "policy.c does not compile cleanly with " << flags;
  ASSERT_EQ(RunQuietly(flags + "-fPIC -shared " + (out / "policy.c").string() + " -o " +
                       (out / "libpolicy.so").string() + " -lm"),
            0);
  void* library = dlopen((out / "libpolicy.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(library, nullptr) << dlerror();
  auto c_act = reinterpret_cast<ActFn>(dlsym(library, "dronerl_policy_act"));
  auto c_logits = reinterpret_cast<LogitsFn>(dlsym(library, "dronerl_policy_logits"));
  ASSERT_TRUE(c_act && c_logits);

  proto::Checkpoint checkpoint;
  ASSERT_TRUE(ReadCheckpointFile(checkpoint_, &checkpoint).ok());
  auto policy = std::make_shared<PolicySnapshot>();
  ASSERT_TRUE(FromProto(checkpoint.weights(), policy.get()).ok());
  Config config =
      ParseConfig(checkpoint.config_yaml(), checkpoint_, {"env.routes.eval_routes=200"});

  // >= 100,000 observations from real flights over the training routes: the C++ greedy
  // action, one step in four random so the flights reach states the policy alone would not.
  DroneEnv env(SharedWorld(config.env));
  std::mt19937_64 rng(7);
  std::vector<float> obs(kDroneObservationSize), cpp_logits, c_logits_v(kDroneActionCount);
  long long observations = 0, mismatches = 0, exact = 0, flights = 0;
  double worst_relative = 0;
  std::vector<int> actions_seen(kDroneActionCount, 0);
  env.Reset(rng(), obs);
  while (observations < 100000) {
    const int cpp = CppAct(*policy, obs.data(), &cpp_logits);
    const int c = c_act(obs.data());
    c_logits(obs.data(), c_logits_v.data());
    mismatches += cpp != c;
    bool same = true;
    for (int a = 0; a < kDroneActionCount; ++a) {
      const double scale = std::max({std::fabs(cpp_logits[a]), std::fabs(c_logits_v[a]), 1e-30f});
      worst_relative = std::max(worst_relative, std::fabs(cpp_logits[a] - c_logits_v[a]) / scale);
      same = same && cpp_logits[a] == c_logits_v[a];
    }
    exact += same;
    ++observations;
    ++actions_seen[cpp];
    const int action = rng() % 4 == 0 ? static_cast<int>(rng() % kDroneActionCount) : cpp;
    if (env.Step(action, obs).done()) {
      env.Reset(rng(), obs);
      ++flights;
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << observations << " observations";
  EXPECT_LE(worst_relative, 1e-5);
  std::cout << observations << " observations from " << flights << " flights: " << mismatches
            << " action mismatches, " << exact << " bit-identical logit rows, worst relative "
            << worst_relative << std::endl;
  EXPECT_GE(std::count_if(actions_seen.begin(), actions_seen.end(), [](int n) { return n > 0; }), 2)
      << "the policy is constant on these states: the comparison would prove little";

  // 200 evaluation routes flown by each, with the same per-route noise.
  std::vector<int> ids(200);
  std::iota(ids.begin(), ids.end(), 0);
  const auto world = SharedWorld(config.env);
  const auto cpp_results = FlyRoutes(world, "eval", ids, 1, [&]() -> std::unique_ptr<RouteAgent> {
    return std::make_unique<PolicyAgent>(policy);
  });
  const auto c_results = FlyRoutes(world, "eval", ids, 1, [&]() -> std::unique_ptr<RouteAgent> {
    return std::make_unique<CPolicyAgent>(c_act);
  });
  ASSERT_EQ(cpp_results.size(), 200u);
  int same_outcomes = 0;
  for (size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(cpp_results[i].outcome, c_results[i].outcome) << "route " << i;
    EXPECT_EQ(cpp_results[i].steps, c_results[i].steps) << "route " << i;
    EXPECT_EQ(cpp_results[i].flight_time_s, c_results[i].flight_time_s) << "route " << i;
    same_outcomes += cpp_results[i].outcome == c_results[i].outcome;
  }
  std::cout << same_outcomes << " of 200 eval routes: the same outcome" << std::endl;
  dlclose(library);
}

// A policy whose depth grid fed only its critic flies on the paper's 12 floats: the export takes
// those alone, and its logits on them are the C++ policy's on the whole observation.
TEST_F(ExportCTest, ACriticOnlyDepthGridIsLeftOffTheDrone) {
  const fs::path run = dir_ / "critic-only";
  const Config config =
      LoadConfig(std::string(DRONERL_SOURCE_DIR) + "/configs/smoke.yaml",
                 {"env.sensors.depth.width=4", "env.sensors.depth.height=2",
                  "env.sensors.depth.critic_only=true", "train.total_env_steps=6000"});
  const std::string checkpoint =
      RunSerialTraining(config, {(run / "run").string(), false}).last_checkpoint;
  const fs::path out = run / "c";
  ASSERT_EQ(RunQuietly(std::string(DRONERL_BIN_DIR) + "/dronerl export --checkpoint " + checkpoint +
                       " --format c --out " + out.string()),
            0);
  std::stringstream header;
  header << std::ifstream(out / "policy.h").rdbuf();
  EXPECT_NE(header.str().find("#define DRONERL_OBS_SIZE 12\n"), std::string::npos) << header.str();
  EXPECT_NE(header.str().find("obs 20 (actor 12)"), std::string::npos) << header.str();
  ASSERT_EQ(
      RunQuietly("gcc -std=c99 -Wall -Wextra -Werror -O2 -fPIC -shared " +
                 (out / "policy.c").string() + " -o " + (out / "libpolicy.so").string() + " -lm"),
      0);
  void* library = dlopen((out / "libpolicy.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(library, nullptr) << dlerror();
  auto c_logits = reinterpret_cast<LogitsFn>(dlsym(library, "dronerl_policy_logits"));
  ASSERT_TRUE(c_logits);
  proto::Checkpoint saved;
  ASSERT_TRUE(ReadCheckpointFile(checkpoint, &saved).ok());
  PolicySnapshot policy;
  ASSERT_TRUE(FromProto(saved.weights(), &policy).ok());
  DroneEnv env(SharedWorld(config.env));
  ASSERT_EQ(env.observation_size(), 20);
  std::mt19937_64 rng(3);
  std::vector<float> obs(20), norm(20), c_out(kDroneActionCount);
  MatrixRM cpp_out;
  env.Reset(rng(), obs);
  double worst_relative = 0;
  for (int i = 0; i < 5000; ++i) {
    policy.norm.Normalize(obs, norm);
    policy.net.Logits(Eigen::Map<const MatrixRM>(norm.data(), 1, 20), &cpp_out);
    const std::vector<float> paper_floats(obs.begin(), obs.begin() + 12);
    c_logits(paper_floats.data(), c_out.data());
    for (int a = 0; a < kDroneActionCount; ++a)
      worst_relative =
          std::max(worst_relative, static_cast<double>(std::fabs(cpp_out(0, a) - c_out[a]) /
                                                       std::max(std::fabs(cpp_out(0, a)), 1e-30f)));
    if (env.Step(static_cast<int>(rng() % kDroneActionCount), obs).done()) env.Reset(rng(), obs);
  }
  EXPECT_LE(worst_relative, 1e-5);
  dlclose(library);
}

// A recurrent policy exports dronerl_policy_step(state, obs): its state moves as the C++
// actor's does, its logits are the C++ ones bit for bit along whole flights, and 200 eval
// routes flown with it in the loop end as PolicyAgent's do.
using StepFn = int (*)(float*, const float*);
using StateLogitsFn = int (*)(float*, const float*, float*);
using ResetFn = void (*)(float*);

class CRecurrentAgent : public RouteAgent {
 public:
  CRecurrentAgent(StepFn step, ResetFn reset, int state_size)
      : step_(step), reset_(reset), state_(static_cast<size_t>(state_size)) {}
  void Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) override {
    if (obs.size() != static_cast<size_t>(kDroneObservationSize))
      throw std::invalid_argument("the C policy takes the default drone's observation");
    reset_(state_.data());
  }
  DroneCommand Decide(DroneEnv& env, std::span<const float> obs) override {
    return DroneCommand::Action(step_(state_.data(), obs.data()));
  }

 private:
  StepFn step_;
  ResetFn reset_;
  std::vector<float> state_;
};

TEST_F(ExportCTest, ARecurrentPolicyStepsItsStateBitForBit) {
  const fs::path run = dir_ / "recurrent";
  const Config config =
      LoadConfig(std::string(DRONERL_SOURCE_DIR) + "/configs/smoke.yaml",
                 {"network.hidden=[32]", "network.recurrent.kind=gru", "network.recurrent.size=16",
                  "train.total_env_steps=12000", "env.routes.eval_routes=200"});
  const std::string checkpoint =
      RunSerialTraining(config, {(run / "run").string(), false}).last_checkpoint;
  const fs::path out = run / "c";
  ASSERT_EQ(RunQuietly(std::string(DRONERL_BIN_DIR) + "/dronerl export --checkpoint " + checkpoint +
                       " --format c --out " + out.string()),
            0);
  std::stringstream header;
  header << std::ifstream(out / "policy.h").rdbuf();
  EXPECT_NE(header.str().find("#define DRONERL_STATE_SIZE 16\n"), std::string::npos)
      << header.str();
  ASSERT_EQ(
      RunQuietly("gcc -std=c99 -Wall -Wextra -Werror -O2 -fPIC -shared " +
                 (out / "policy.c").string() + " -o " + (out / "libpolicy.so").string() + " -lm"),
      0);
  void* library = dlopen((out / "libpolicy.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(library, nullptr) << dlerror();
  auto c_step = reinterpret_cast<StepFn>(dlsym(library, "dronerl_policy_step"));
  auto c_logits = reinterpret_cast<StateLogitsFn>(dlsym(library, "dronerl_policy_logits"));
  auto c_reset = reinterpret_cast<ResetFn>(dlsym(library, "dronerl_policy_reset"));
  ASSERT_TRUE(c_step && c_logits && c_reset);
  proto::Checkpoint saved;
  ASSERT_TRUE(ReadCheckpointFile(checkpoint, &saved).ok());
  auto policy = std::make_shared<PolicySnapshot>();
  ASSERT_TRUE(FromProto(saved.weights(), policy.get()).ok());
  ASSERT_EQ(policy->net.shape().actor_state_size(), 16);

  // Whole flights, one step in four random: the states and logits of both, step by step.
  DroneEnv env(SharedWorld(config.env));
  std::mt19937_64 rng(5);
  std::vector<float> obs(kDroneObservationSize), norm(kDroneObservationSize);
  std::vector<float> cpp_state(16, 0.0f), c_state(16), cpp_logits(kDroneActionCount),
      c_out(kDroneActionCount);
  c_reset(c_state.data());
  env.Reset(rng(), obs);
  long long rows = 0, exact = 0;
  for (int i = 0; i < 20000; ++i) {
    policy->norm.Normalize(obs, norm);
    policy->net.ActorStep(norm.data(), norm.size(), 1, cpp_state.data(), 16, cpp_logits.data());
    c_logits(c_state.data(), obs.data(), c_out.data());
    ++rows;
    exact += cpp_logits == c_out && cpp_state == c_state;
    const int action =
        rng() % 4 == 0 ? static_cast<int>(rng() % kDroneActionCount) : GreedyAction(cpp_logits);
    if (env.Step(action, obs).done()) {
      env.Reset(rng(), obs);
      std::fill(cpp_state.begin(), cpp_state.end(), 0.0f);
      c_reset(c_state.data());
    }
  }
  EXPECT_EQ(exact, rows) << "steps whose logits and state are bit-identical";
  std::vector<int> ids(200);
  std::iota(ids.begin(), ids.end(), 0);
  const auto world = SharedWorld(config.env);
  const auto cpp_results = FlyRoutes(world, "eval", ids, 1, [&]() -> std::unique_ptr<RouteAgent> {
    return std::make_unique<PolicyAgent>(policy);
  });
  const auto c_results = FlyRoutes(world, "eval", ids, 1, [&]() -> std::unique_ptr<RouteAgent> {
    return std::make_unique<CRecurrentAgent>(c_step, c_reset, 16);
  });
  for (size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(cpp_results[i].outcome, c_results[i].outcome) << "route " << i;
    EXPECT_EQ(cpp_results[i].steps, c_results[i].steps) << "route " << i;
  }
  dlclose(library);
}

TEST_F(ExportCTest, RefusesAMissingCheckpoint) {
  EXPECT_NE(
      RunQuietly(std::string(DRONERL_BIN_DIR) + "/dronerl export --checkpoint " +
                 (dir_ / "missing.pb").string() + " --format c --out " + (dir_ / "x").string()),
      0);
  EXPECT_FALSE(fs::exists(dir_ / "x" / "policy.c"));
}

}  // namespace
}  // namespace dronerl
