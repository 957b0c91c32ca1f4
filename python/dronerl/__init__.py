"""dronerl from Python: the drone-navigation env with Gymnasium's conventions, a VectorEnv
stepped in C++, a checkpoint's greedy policy, and a learner's status.

    import dronerl
    env = dronerl.make_env("configs/default.yaml", overrides={"env.town.seed": 3})
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(0)   # info["outcome"] on the last step
    envs = dronerl.VectorEnv(32, config="configs/default.yaml")
    policy = dronerl.Policy.load("runs/x/checkpoints/best.pb"); policy.act(obs)
    dronerl.status("runs/x")                                 # or "tcp://127.0.0.1:PORT"

Only numpy is needed. Bad arguments raise ValueError naming the argument.
"""

import json
import numbers
import os

import numpy as np

from . import _core
from .spaces import Box, Discrete, MultiDiscrete

__all__ = ["make_env", "Env", "VectorEnv", "Policy", "status", "OUTCOMES", "Box", "Discrete",
           "MultiDiscrete"]

#: Outcome names by code: VectorEnv's info["outcome"] holds codes (0 = still running).
OUTCOMES = _core.OUTCOMES

DEFAULT_CONFIG = "configs/default.yaml"


def _override_list(overrides):
    """{"env.town.seed": 3} -> ["env.town.seed=3"], as `--set` takes them."""
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise ValueError(f"overrides must be a dict of 'section.key': value, not {type(overrides).__name__}")
    out = []
    for key, value in overrides.items():
        if not isinstance(key, str) or "." not in key:
            raise ValueError(f"overrides: key {key!r} must be a string 'section.key'")
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, (list, tuple)):
            value = "[" + ", ".join(str(v) for v in value) + "]"
        out.append(f"{key}={value}")
    return out


def _check_config(config):
    if not isinstance(config, (str, os.PathLike)):
        raise ValueError(f"config must be a path to a YAML file, not {type(config).__name__}")
    return os.fspath(config)


def _check_seed(seed):
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be None or an int >= 0, not {seed!r}")
    return int(seed) & 0xFFFFFFFFFFFFFFFF


class Env:
    """One drone (or CartPole) env with Gymnasium's reset/step conventions. Build it with
    make_env()."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, config=DEFAULT_CONFIG, overrides=None):
        self._env = _core._Env(_check_config(config), _override_list(overrides))
        low, high = self._env.bounds()
        self.observation_space = Box(low, high, np.float32)
        self.action_space = Discrete(self._env.action_count)
        self.kind = self._env.kind
        # What each observation float is (the drone's layout follows env.sensors: the state,
        # then range.NAME per range sensor; older frames t-1., ...); empty for CartPole.
        self.observation_names = list(self._env.observation_names)

    def config_yaml(self):
        """The resolved config, every field present."""
        return self._env.config_yaml()

    def reset(self, *, seed=None, options=None):
        """Starts an episode: (obs, info). A seed re-seeds the episode generator (same seed,
        same episodes); options={"route": i, "route_set": "eval"} flies route i of the
        evaluation (or "train") routes with that route's fixed sensor noise."""
        seed = _check_seed(seed)
        route, route_set = None, "eval"
        if options is not None:
            if not isinstance(options, dict):
                raise ValueError(f"options must be a dict, not {type(options).__name__}")
            unknown = set(options) - {"route", "route_set"}
            if unknown:
                raise ValueError(f"options: unknown key(s) {sorted(unknown)}; known: 'route', 'route_set'")
            if "route_set" in options and "route" not in options:
                raise ValueError("options: 'route_set' needs 'route'")
            if "route" in options:
                route = options["route"]
                if isinstance(route, bool) or not isinstance(route, numbers.Integral):
                    raise ValueError(f"options['route'] must be an int, not {route!r}")
                route = int(route)
                route_set = options.get("route_set", "eval")
                if not isinstance(route_set, str):
                    raise ValueError(f"options['route_set'] must be 'eval' or 'train', not {route_set!r}")
        obs = self._env.reset(seed, route, route_set)
        info = {} if route is None else {"route": route, "route_set": route_set}
        return obs, info

    def step(self, action):
        """(obs, reward, terminated, truncated, info); info["outcome"] (a name of OUTCOMES) and
        info["episode"] (return, steps, flight_time_s, path_length_m) on the last step."""
        if isinstance(action, bool) or not isinstance(action, numbers.Integral):
            if isinstance(action, np.ndarray) and action.shape == () and action.dtype.kind in "iu":
                action = int(action)
            else:
                raise ValueError(f"action must be an int in [0, {self.action_space.n}), not {action!r}")
        obs, reward, terminated, truncated, outcome = self._env.step(int(action))
        info = {}
        if terminated or truncated:
            info["outcome"] = OUTCOMES[outcome]
            info["episode"] = self._env.summary()
        return obs, reward, terminated, truncated, info

    def close(self):
        pass


def make_env(config=DEFAULT_CONFIG, overrides=None):
    """An Env from a YAML config (a relative path is looked up in the current directory, then
    in the source tree) with `--set`-style overrides: {"env.town.seed": 3}."""
    return Env(config, overrides)


class VectorEnv(_core._VectorEnv):
    """num_envs envs stepped together in C++ with the GIL released: step(actions) takes an int
    array of shape (num_envs,) and returns batched numpy arrays (obs, rewards, terminated,
    truncated, info).

    Autoreset follows Gymnasium 1.x, in the mode chosen (autoreset_mode):
      "next_step" (the default, Gymnasium's default): an env that ended at step t is reset by
        step t+1, which ignores its action and returns its first observation, reward 0 and
        terminated = truncated = False.
      "same_step": an env that ends is reset within the step; obs holds the new episode's first
        observation, info["final_obs"] the ended episode's last one (mask info["_final_obs"]).
    Where an episode ended at this step, info["outcome"] holds its code (a name via
    dronerl.OUTCOMES), info["episode_return"] and info["episode_steps"] its figures; the masks
    info["_outcome"] etc. say which envs ended. reset(seed=s) seeds env i with s + i, so env i
    equals make_env(...).reset(seed=s + i) followed by reset() after each episode.

    One thread at a time: step and reset release the GIL, so a second thread that calls either
    while another is inside raises RuntimeError at once (no lock, no waiting), and the first goes
    on undisturbed. Use one VectorEnv per thread.
    """

    def __init__(self, num_envs, config=DEFAULT_CONFIG, overrides=None, autoreset_mode="next_step"):
        if isinstance(num_envs, bool) or not isinstance(num_envs, numbers.Integral) or num_envs < 1:
            raise ValueError(f"num_envs must be an int >= 1, not {num_envs!r}")
        if autoreset_mode not in ("next_step", "same_step"):
            raise ValueError(f"autoreset_mode must be 'next_step' or 'same_step', not {autoreset_mode!r}")
        super().__init__(int(num_envs), _check_config(config), _override_list(overrides), autoreset_mode)
        low, high = self.bounds()
        self.single_observation_space = Box(low, high, np.float32)
        self.observation_space = Box(np.tile(low, (self.num_envs, 1)), np.tile(high, (self.num_envs, 1)),
                                     np.float32)
        self.single_action_space = Discrete(self.action_count)
        self.action_space = MultiDiscrete([self.action_count] * self.num_envs)

    def reset(self, *, seed=None, options=None):
        """Resets every env: (obs [num_envs, obs_size], info {})."""
        if options is not None:
            raise ValueError("VectorEnv.reset takes no options (fly given routes with make_env)")
        return self._reset(_check_seed(seed)), {}

    def close(self):
        pass


class Policy:
    """A checkpoint's greedy policy: act(obs) -> the most probable action, logits(obs) -> the
    actor's logits, both on raw observations (the checkpoint's normaliser is applied) of shape
    (obs_size,) or (batch, obs_size). The arithmetic is the C++ agents' own, so the actions are
    the ones `dronerl eval` flies.

    A recurrent policy (network.recurrent.kind: gru; state_size > 0) remembers: pass each row's
    state and keep the one it returns, act(obs, state) -> (actions, state), starting every
    episode from initial_state() (zeros); without a state it raises ValueError. A feed-forward
    policy has no state: act(obs) -> actions."""

    def __init__(self, core):
        self._policy = core
        self.observation_size = core.observation_size
        self.action_count = core.action_count
        self.version = core.version
        #: Floats of recurrent state per observation row (0: feed-forward).
        self.state_size = core.state_size

    def initial_state(self, batch=None):
        """The state an episode starts from: zeros of shape (state_size,), or (batch, state_size)."""
        shape = (self.state_size,) if batch is None else (int(batch), self.state_size)
        return np.zeros(shape, dtype=np.float32)

    @staticmethod
    def load(checkpoint):
        if not isinstance(checkpoint, (str, os.PathLike)):
            raise ValueError(f"checkpoint must be a path, not {type(checkpoint).__name__}")
        return Policy(_core._Policy.load(os.fspath(checkpoint)))

    def config_yaml(self):
        """The config of the run that trained it (its world, for make_env)."""
        return self._policy.config_yaml

    def _state_argument(self, state, with_state):
        if self.state_size > 0 and not with_state:
            raise ValueError("this policy is recurrent: pass its state, act(obs, state) -> "
                             "(actions, state), starting from policy.initial_state()")
        return None if state is None else np.asarray(state, dtype=np.float32)

    def act(self, obs, state=None):
        """int for one observation, an int64 array for a batch; with a state (recurrent
        policies), the tuple (actions, next state)."""
        with_state = state is not None
        actions, next_state = self._policy.act(np.asarray(obs, dtype=np.float32),
                                               self._state_argument(state, with_state))
        return (actions, next_state) if with_state else actions

    def logits(self, obs, state=None):
        """The actor's logits; with a state, the tuple (logits, next state)."""
        with_state = state is not None
        logits, next_state = self._policy.logits(np.asarray(obs, dtype=np.float32),
                                                 self._state_argument(state, with_state))
        return (logits, next_state) if with_state else logits


def status(endpoint_or_run_dir, timeout_s=1.5):
    """A learner's status as a dict: from its status endpoint ("tcp://HOST:PORT") or its run
    directory (read from RUN_DIR/endpoints.json). ValueError when the argument names neither,
    TimeoutError when no learner answers."""
    target = os.fspath(endpoint_or_run_dir) if isinstance(endpoint_or_run_dir, os.PathLike) else endpoint_or_run_dir
    if not isinstance(target, str) or not target:
        raise ValueError(f"status needs an endpoint 'tcp://HOST:PORT' or a run directory, not {endpoint_or_run_dir!r}")
    if not (isinstance(timeout_s, numbers.Real) and timeout_s > 0):
        raise ValueError(f"timeout_s must be > 0, not {timeout_s!r}")
    if "://" in target:
        endpoint = target
    elif os.path.isdir(target):
        endpoint = _core.status_endpoint(target)
    else:
        raise ValueError(f"status: '{target}' is neither an endpoint (tcp://HOST:PORT) nor a run directory")
    try:
        return json.loads(_core.status_json(endpoint, int(timeout_s * 1000)))
    except RuntimeError as e:
        raise TimeoutError(f"status of {endpoint}: {e}") from None
