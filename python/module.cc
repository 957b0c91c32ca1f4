// The dronerl._core extension: binds GymEnv, VectorEnv and PolicyModel to numpy (pybind11).
// dronerl/__init__.py wraps them in the public API (make_env, VectorEnv, Policy, status) and
// checks arguments there; this file only converts arrays and releases the GIL around C++ work.
// Outcome names are the evaluation report's (reached, crash_obstacle, ...).
// C++'s std::invalid_argument and ConfigError arrive in Python as ValueError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/agents/eval_report.h"
#include "common/app/config.h"
#include "common/app/status_client.h"
#include "python/gym_env.h"
#include "python/policy_model.h"
#include "python/vector_env.h"

namespace py = pybind11;

namespace dronerl {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A config path as given, else relative to the source tree (so the default
// "configs/default.yaml" works from any directory); ValueError when neither exists.
Config LoadConfigFor(const std::string& path, const std::vector<std::string>& overrides) {
  std::filesystem::path p(path);
  if (!std::filesystem::exists(p) && p.is_relative() &&
      std::filesystem::exists(std::filesystem::path(DRONERL_SOURCE_DIR) / p))
    p = std::filesystem::path(DRONERL_SOURCE_DIR) / p;
  if (!std::filesystem::exists(p))
    throw std::invalid_argument("config file '" + path + "' not found");
  return LoadConfig(p.string(), overrides);
}

// Raw observations as a [rows][width] float32 C array; ValueError for any other shape.
FloatArray ObservationRows(const py::array& obs, int width, const char* what, bool* single) {
  FloatArray a = FloatArray::ensure(obs);
  if (!a) throw std::invalid_argument(std::string(what) + ": obs must be a float array");
  *single = a.ndim() == 1;
  if ((a.ndim() != 1 && a.ndim() != 2) || a.shape(a.ndim() - 1) != width)
    throw std::invalid_argument(std::string(what) + ": obs must have shape (" +
                                std::to_string(width) + ",) or (batch, " + std::to_string(width) +
                                ")");
  return a;
}

// A recurrent policy's state for `rows` rows, as a fresh array the step may move on: a copy of
// `state` ((state_size,) for one observation, (rows, state_size) for a batch), or zeros when
// it is None (an episode's start). Empty for a feed-forward policy, which takes no state.
py::array_t<float> StateRows(const PolicyModel& p, const py::object& state, int rows, bool single,
                             const char* what) {
  const int width = p.state_size();
  py::array_t<float> out =
      single
          ? py::array_t<float>(width)
          : py::array_t<float>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(width)});
  float* data = out.mutable_data();
  const size_t n = static_cast<size_t>(rows) * width;
  if (state.is_none()) {
    std::fill(data, data + n, 0.0f);
    return out;
  }
  if (width == 0)
    throw std::invalid_argument(std::string(what) +
                                ": this policy is feed-forward; it takes no state");
  FloatArray a = FloatArray::ensure(state);
  const bool fits = a && (single ? a.ndim() == 1 && a.shape(0) == width
                                 : a.ndim() == 2 && a.shape(0) == rows && a.shape(1) == width);
  if (!fits)
    throw std::invalid_argument(
        std::string(what) + ": state must have shape " +
        (single ? "(" + std::to_string(width) + ",)"
                : "(" + std::to_string(rows) + ", " + std::to_string(width) + ")") +
        ", as initial_state() gives");
  std::copy(a.data(), a.data() + n, data);
  return out;
}

py::dict SummaryDict(const EpisodeSummary& s) {
  py::dict d;
  d["return"] = s.episode_return;
  d["steps"] = s.steps;
  d["flight_time_s"] = s.sim_time_s;
  d["path_length_m"] = s.path_length_m;
  return d;
}

void BindEnv(py::module_& m) {
  py::class_<GymEnv>(m, "_Env")
      .def(py::init([](const std::string& config, const std::vector<std::string>& overrides) {
        return std::make_unique<GymEnv>(LoadConfigFor(config, overrides));
      }))
      .def_property_readonly("observation_size", &GymEnv::observation_size)
      .def_property_readonly("action_count", &GymEnv::action_count)
      .def_property_readonly("kind", [](const GymEnv& e) { return e.config().env.kind; })
      .def_property_readonly("observation_names",
                             [](const GymEnv& e) {
                               // The drone's layout (observation_layout.h), older frames
                               // prefixed t-1., t-2., ...; empty for CartPole.
                               std::vector<std::string> names;
                               const EnvOptions& env = e.config().env;
                               if (env.kind != "drone") return names;
                               const std::vector<std::string> frame = DroneFrameNames(env);
                               for (int k = 0; k < env.sensors.history; ++k)
                                 for (const std::string& n : frame)
                                   names.push_back(k == 0 ? n : "t-" + std::to_string(k) + "." + n);
                               return names;
                             })
      .def("config_yaml", [](const GymEnv& e) { return ConfigToYaml(e.config()); })
      .def("bounds",
           [](const GymEnv& e) {
             const ObservationBounds b = e.bounds();
             return py::make_tuple(py::array_t<float>(b.low.size(), b.low.data()),
                                   py::array_t<float>(b.high.size(), b.high.data()));
           })
      .def("reset",
           [](GymEnv& e, std::optional<uint64_t> seed, std::optional<int> route,
              const std::string& route_set) {
             py::array_t<float> obs(e.observation_size());
             RouteChoice choice{route.value_or(0), route_set};
             e.Reset(seed, route ? &choice : nullptr,
                     {obs.mutable_data(), static_cast<size_t>(obs.size())});
             return obs;
           })
      .def("step",
           [](GymEnv& e, int action) {
             py::array_t<float> obs(e.observation_size());
             const StepResult r =
                 e.Step(action, {obs.mutable_data(), static_cast<size_t>(obs.size())});
             return py::make_tuple(obs, r.reward, r.terminated, r.truncated,
                                   static_cast<int>(r.outcome));
           })
      .def("summary", [](const GymEnv& e) { return SummaryDict(e.summary()); });
}

void BindVectorEnv(py::module_& m) {
  py::class_<VectorEnv>(m, "_VectorEnv", py::dynamic_attr())
      .def(py::init([](int num_envs, const std::string& config,
                       const std::vector<std::string>& overrides, const std::string& mode) {
             return std::make_unique<VectorEnv>(LoadConfigFor(config, overrides), num_envs,
                                                ParseAutoresetMode(mode));
           }),
           py::arg("num_envs"), py::arg("config"), py::arg("overrides"), py::arg("autoreset_mode"))
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("observation_size", &VectorEnv::observation_size)
      .def_property_readonly("action_count", &VectorEnv::action_count)
      .def_property_readonly("autoreset_mode",
                             [](const VectorEnv& v) {
                               return v.mode() == AutoresetMode::kNextStep ? "next_step"
                                                                           : "same_step";
                             })
      .def("bounds",
           [](const VectorEnv& v) {
             const ObservationBounds b = v.env(0).bounds();
             return py::make_tuple(py::array_t<float>(b.low.size(), b.low.data()),
                                   py::array_t<float>(b.high.size(), b.high.data()));
           })
      .def("_reset",
           [](VectorEnv& v, std::optional<uint64_t> seed) {
             py::array_t<float> obs({v.num_envs(), v.observation_size()});
             float* out = obs.mutable_data();
             py::gil_scoped_release release;
             v.Reset(seed, out);
             return obs;
           })
      .def("step", [](VectorEnv& v, const py::array& actions_in) {
        const py::ssize_t n = v.num_envs(), width = v.observation_size();
        const char kind = actions_in.dtype().kind();
        if (kind != 'i' && kind != 'u')
          throw std::invalid_argument("actions must be an integer array, not dtype " +
                                      std::string(py::str(actions_in.dtype())));
        if (actions_in.ndim() != 1 || actions_in.shape(0) != n)
          throw std::invalid_argument("actions must have shape (" + std::to_string(n) + ",)");
        auto actions =
            py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(actions_in);
        py::array_t<float> obs({n, width}), rewards(n), episode_return(n);
        py::array_t<bool> terminated(n), truncated(n), ended(n);
        py::array_t<int8_t> outcome(n);
        py::array_t<int32_t> episode_steps(n);
        const bool same_step = v.mode() == AutoresetMode::kSameStep;
        py::array_t<float> final_obs =
            same_step ? py::array_t<float>({n, width}) : py::array_t<float>();
        VectorStepOutput out{obs.mutable_data(),
                             rewards.mutable_data(),
                             terminated.mutable_data(),
                             truncated.mutable_data(),
                             ended.mutable_data(),
                             outcome.mutable_data(),
                             episode_return.mutable_data(),
                             episode_steps.mutable_data(),
                             same_step ? final_obs.mutable_data() : nullptr};
        {
          py::gil_scoped_release release;
          v.Step(actions.data(), out);
        }
        py::dict info;
        info["outcome"] = outcome;
        info["_outcome"] = ended;
        info["episode_return"] = episode_return;
        info["_episode_return"] = ended;
        info["episode_steps"] = episode_steps;
        info["_episode_steps"] = ended;
        if (same_step) {
          info["final_obs"] = final_obs;
          info["_final_obs"] = ended;
        }
        return py::make_tuple(obs, rewards, terminated, truncated, info);
      });
}

void BindPolicy(py::module_& m) {
  py::class_<PolicyModel>(m, "_Policy")
      .def_static("load", &PolicyModel::Load)
      .def_property_readonly("observation_size", &PolicyModel::observation_size)
      .def_property_readonly("action_count", &PolicyModel::action_count)
      .def_property_readonly("version", &PolicyModel::version)
      .def_property_readonly("config_yaml", &PolicyModel::config_yaml)
      .def_property_readonly("state_size", &PolicyModel::state_size)
      .def("act",
           [](const PolicyModel& p, const py::array& obs_in, const py::object& state_in) {
             bool single = false;
             FloatArray obs = ObservationRows(obs_in, p.observation_size(), "act", &single);
             const int rows = single ? 1 : static_cast<int>(obs.shape(0));
             py::array_t<float> state = StateRows(p, state_in, rows, single, "act");
             py::array_t<int64_t> actions(rows);
             int64_t* out = actions.mutable_data();
             Status acted;
             {
               py::gil_scoped_release release;
               acted = p.Act(obs.data(), rows, state.mutable_data(), out);
             }
             if (!acted.ok()) throw std::invalid_argument("act: " + acted.message());
             py::object chosen = single ? py::object(py::int_(out[0])) : py::object(actions);
             return py::make_tuple(chosen, state);
           })
      .def("logits", [](const PolicyModel& p, const py::array& obs_in, const py::object& state_in) {
        bool single = false;
        FloatArray obs = ObservationRows(obs_in, p.observation_size(), "logits", &single);
        const int rows = single ? 1 : static_cast<int>(obs.shape(0));
        py::array_t<float> state = StateRows(p, state_in, rows, single, "logits");
        py::array_t<float> logits =
            single ? py::array_t<float>(p.action_count())
                   : py::array_t<float>({static_cast<py::ssize_t>(rows),
                                         static_cast<py::ssize_t>(p.action_count())});
        float* out = logits.mutable_data();
        Status computed;
        {
          py::gil_scoped_release release;
          computed = p.Logits(obs.data(), rows, state.mutable_data(), out);
        }
        if (!computed.ok()) throw std::invalid_argument("logits: " + computed.message());
        return py::make_tuple(logits, state);
      });
}

}  // namespace
}  // namespace dronerl

PYBIND11_MODULE(_core, m) {
  using namespace dronerl;
  m.doc() = "dronerl's C++ core: envs, the vector env, policies, status (see dronerl/__init__.py)";
  // pybind11 takes a translator as void (*)(std::exception_ptr), so p is taken by value.
  py::register_exception_translator(
      [](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
        try {
          if (p) std::rethrow_exception(p);
        } catch (const ConfigError& e) {
          PyErr_SetString(PyExc_ValueError, e.what());
        }
      });
  py::list outcomes;
  for (int i = 0; i < kOutcomeCount; ++i)
    outcomes.append(ReportOutcomeName(static_cast<Outcome>(i)));
  m.attr("OUTCOMES") = py::tuple(outcomes);
  m.attr("SOURCE_DIR") = DRONERL_SOURCE_DIR;
  BindEnv(m);
  BindVectorEnv(m);
  BindPolicy(m);
  m.def(
      "status_json",
      [](const std::string& endpoint, int timeout_ms) {
        StatusAnswer answer;
        {
          py::gil_scoped_release release;
          answer = QueryStatus(endpoint, timeout_ms, 2);
        }
        if (!answer.ok) throw std::runtime_error(answer.error);
        return answer.json;
      },
      py::arg("endpoint"), py::arg("timeout_ms"));
  m.def(
      "status_endpoint",
      [](const std::string& run_dir) {
        std::string error;
        std::string endpoint = EndpointFromRunDir(run_dir, "status", &error);
        if (endpoint.empty()) throw std::invalid_argument(error);
        return endpoint;
      },
      py::arg("run_dir"));
}
