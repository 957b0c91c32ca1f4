"""VectorEnv: equal to N single envs stepped alike, in both autoreset modes; batched shapes
and dtypes; bad actions raise ValueError before any env moves."""

import numpy as np
import pytest

import dronerl

N = 4
STEPS = 400  # with climbing-biased actions, several episodes end in every env


def biased_actions(rng, n):
    # +z twice as often as the rest: drones leave through the ceiling, so autoreset happens.
    return rng.choice(6, size=n, p=[0.15, 0.15, 0.15, 0.15, 0.3, 0.1])


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_vector_env_equals_single_envs(smoke_config, mode):
    venv = dronerl.VectorEnv(N, config=smoke_config, autoreset_mode=mode)
    singles = [dronerl.make_env(smoke_config) for _ in range(N)]
    obs, info = venv.reset(seed=10)
    assert info == {} and obs.shape == (N, 12) and obs.dtype == np.float32
    expected = np.stack([e.reset(seed=10 + i)[0] for i, e in enumerate(singles)])
    np.testing.assert_array_equal(obs, expected)
    pending = [False] * N  # next_step: the single env resets at the step after it ended
    rng = np.random.default_rng(1)
    ended_total = 0
    for _ in range(STEPS):
        actions = biased_actions(rng, N)
        obs, rewards, terminated, truncated, info = venv.step(actions)
        assert rewards.dtype == np.float32 and terminated.dtype == np.bool_
        for i, env in enumerate(singles):
            if pending[i]:
                o, _ = env.reset()
                pending[i] = False
                np.testing.assert_array_equal(obs[i], o)
                assert rewards[i] == 0 and not terminated[i] and not truncated[i]
                assert not info["_outcome"][i]
                continue
            o, r, te, tr, inf = env.step(int(actions[i]))
            assert rewards[i] == np.float32(r) and terminated[i] == te and truncated[i] == tr
            assert info["_outcome"][i] == (te or tr)
            if te or tr:
                ended_total += 1
                assert dronerl.OUTCOMES[info["outcome"][i]] == inf["outcome"]
                assert info["episode_steps"][i] == inf["episode"]["steps"]
                if mode == "same_step":
                    np.testing.assert_array_equal(info["final_obs"][i], o)
                    assert info["_final_obs"][i]
                    o, _ = env.reset()
                else:
                    pending[i] = True
            np.testing.assert_array_equal(obs[i], o)
    assert ended_total >= N, "too few episodes ended to test autoreset"


def test_spaces(smoke_config):
    venv = dronerl.VectorEnv(3, config=smoke_config)
    assert venv.num_envs == 3
    assert venv.single_observation_space.shape == (12,)
    assert venv.observation_space.shape == (3, 12)
    assert venv.single_action_space.n == 6
    assert venv.action_space.nvec.tolist() == [6, 6, 6]
    assert venv.autoreset_mode == "next_step"


@pytest.mark.parametrize("actions, message", [
    (np.array([0, 1, 6]), r"actions\[2\] = 6"),
    (np.array([0, -1, 0]), r"actions\[1\] = -1"),
    (np.array([0.0, 1.0, 2.0]), "integer"),
    (np.array([0, 1]), r"shape \(3,\)"),
    (np.zeros((3, 1), dtype=np.int64), r"shape \(3,\)"),
])
def test_bad_actions(smoke_config, actions, message):
    venv = dronerl.VectorEnv(3, config=smoke_config)
    obs, _ = venv.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        venv.step(actions)
    # Nothing moved: the next good step equals a fresh vector env's first step.
    fresh = dronerl.VectorEnv(3, config=smoke_config)
    fresh.reset(seed=0)
    a = np.array([1, 2, 3], dtype=np.int32)
    np.testing.assert_array_equal(venv.step(a)[0], fresh.step(a)[0])


@pytest.mark.parametrize("kwargs, message", [
    ({"num_envs": 0}, "num_envs"),
    ({"num_envs": 2.5}, "num_envs"),
    ({"num_envs": 2, "autoreset_mode": "sometimes"}, "autoreset_mode"),
    ({"num_envs": 2, "overrides": {"train.num_envs": "many"}}, "num_envs"),
])
def test_bad_construction(smoke_config, kwargs, message):
    with pytest.raises(ValueError, match=message):
        dronerl.VectorEnv(config=smoke_config, **kwargs)


def test_step_before_reset(smoke_config):
    venv = dronerl.VectorEnv(2, config=smoke_config)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step(np.zeros(2, dtype=np.int64))
