"""make_env: Gymnasium's reset/step conventions, determinism by seed, given routes, spaces, and
bad arguments raising ValueError with a clear message."""

import numpy as np
import pytest

import dronerl


def fly(env, actions, seed=None, options=None):
    """Steps `actions` from a reset; returns the observations, rewards and last info."""
    obs, _ = env.reset(seed=seed, options=options)
    seen, rewards, info = [obs], [], {}
    for a in actions:
        obs, r, terminated, truncated, info = env.step(a)
        seen.append(obs)
        rewards.append(r)
        if terminated or truncated:
            break
    return np.array(seen), np.array(rewards), info


def test_reset_and_step_follow_gymnasium(smoke_config):
    env = dronerl.make_env(smoke_config)
    obs, info = env.reset(seed=1)
    assert isinstance(info, dict)
    assert obs.shape == env.observation_space.shape == (12,)
    assert obs.dtype == np.float32 == env.observation_space.dtype
    assert env.action_space.n == 6
    assert env.observation_space.contains(obs)
    out = env.step(0)
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert obs.shape == (12,) and isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    # Climbing straight up ends the episode (ceiling: out of bounds) with an outcome.
    for _ in range(10_000):
        obs, reward, terminated, truncated, info = env.step(4)
        if terminated or truncated:
            break
    assert terminated or truncated
    assert info["outcome"] in dronerl.OUTCOMES and info["outcome"] != "running"
    assert info["episode"]["steps"] > 0
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)  # the episode is over: reset first
    env.reset()
    env.step(1)


def test_truncation_is_a_timeout(smoke_config):
    env = dronerl.make_env(smoke_config, overrides={"env.episode.max_flight_s": 1.0})
    env.reset(seed=3)
    for _ in range(100):
        _, _, terminated, truncated, info = env.step(0 if _ % 2 else 1)  # hover in place
        if terminated or truncated:
            break
    assert truncated and not terminated and info["outcome"] == "timeout"


def test_same_seed_same_episodes(smoke_config):
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 6, size=300)
    a, b = dronerl.make_env(smoke_config), dronerl.make_env(smoke_config)
    obs_a, rew_a, _ = fly(a, actions, seed=42)
    obs_b, rew_b, _ = fly(b, actions, seed=42)
    np.testing.assert_array_equal(obs_a, obs_b)
    np.testing.assert_array_equal(rew_a, rew_b)
    # The stream goes on without a seed, the same in both.
    np.testing.assert_array_equal(a.reset()[0], b.reset()[0])
    obs_c, _, _ = fly(a, actions, seed=43)
    assert not np.array_equal(obs_a[0], obs_c[0])


def test_given_route_is_the_route(smoke_config):
    env = dronerl.make_env(smoke_config)
    obs1, info = env.reset(options={"route": 3, "route_set": "eval"})
    assert info == {"route": 3, "route_set": "eval"}
    obs2, _ = env.reset(seed=99, options={"route": 3})  # eval is the default set
    np.testing.assert_array_equal(obs1, obs2)  # the route's own noise, not the seed's
    obs3, _ = env.reset(options={"route": 3, "route_set": "train"})
    assert not np.array_equal(obs1, obs3)


def test_overrides_change_the_world(smoke_config):
    a = dronerl.make_env(smoke_config, overrides={"env.town.seed": 3})
    b = dronerl.make_env(smoke_config)
    assert "seed: 3" in a.config_yaml()
    # Another town: the same route flown straight ahead meets other obstacles.
    flights = [fly(e, [0] * 60, options={"route": 0})[0] for e in (a, b)]
    assert not np.array_equal(flights[0], flights[1])


@pytest.mark.parametrize("call, message", [
    (lambda c: dronerl.make_env("no/such.yaml"), "not found"),
    (lambda c: dronerl.make_env(c, overrides={"env.town.no_such_key": 1}), "no_such_key"),
    (lambda c: dronerl.make_env(c, overrides={"env.drone.control_hz": -5}), "control_hz"),
    (lambda c: dronerl.make_env(c, overrides=["env.town.seed=3"]), "dict"),
    (lambda c: dronerl.make_env(c, overrides={"seed": 3}), "section.key"),
    (lambda c: dronerl.make_env(c).reset(seed=-1), "seed"),
    (lambda c: dronerl.make_env(c).reset(seed=1.5), "seed"),
    (lambda c: dronerl.make_env(c).reset(options={"route": 50}), "outside the eval set's 50 routes"),
    (lambda c: dronerl.make_env(c).reset(options={"route": -1}), "outside"),
    (lambda c: dronerl.make_env(c).reset(options={"route": 0, "route_set": "test"}), "'eval' or 'train'"),
    (lambda c: dronerl.make_env(c).reset(options={"rout": 0}), "unknown key"),
    (lambda c: dronerl.make_env(c).reset(options={"route": "0"}), "must be an int"),
])
def test_bad_arguments_raise_value_error(smoke_config, call, message):
    with pytest.raises(ValueError, match=message):
        call(smoke_config)


@pytest.mark.parametrize("action", [6, -1, 2.0, "1", None, True])
def test_bad_actions_raise_value_error(smoke_config, action):
    env = dronerl.make_env(smoke_config)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(action)
    env.step(np.int64(2))  # numpy ints are ints


def test_cartpole_env(smoke_config):
    env = dronerl.make_env(smoke_config, overrides={"env.kind": "cartpole"})
    obs, _ = env.reset(seed=0)
    assert obs.shape == (4,) and env.action_space.n == 2
    with pytest.raises(ValueError, match="drone"):
        env.reset(options={"route": 0})


def test_a_sensor_suite_sizes_the_observation_and_its_bounds(smoke_config):
    """configs/sensors5.yaml: 15 floats, the five distances last, each within the range."""
    import os

    path = os.path.join(os.path.dirname(smoke_config), "sensors5.yaml")
    small = {"env.routes.train_routes": 50, "env.routes.eval_routes": 10}
    env = dronerl.make_env(path, overrides=small)
    obs, _ = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape == (15,)
    assert env.observation_space.contains(obs)
    assert np.all(env.observation_space.low[10:] == np.float32(0.2))
    assert np.all(env.observation_space.high[10:] == np.float32(40.0))
    assert np.isinf(env.observation_space.low[:10]).all()
    obs, *_ = env.step(0)
    assert obs.shape == (15,) and np.all((obs[10:] >= 0.2) & (obs[10:] <= 40.0))
    assert env.observation_names[9:] == ["altitude", "range.front", "range.bottom", "range.left",
                                         "range.right", "range.up"]
    two = dronerl.make_env(path, overrides={**small, "env.sensors.history": 2})
    assert len(two.observation_names) == 30 and two.observation_names[15] == "t-1.dx"
    assert dronerl.make_env(smoke_config).observation_names[10:] == ["range.front", "range.bottom"]
