"""VectorEnv refuses concurrent use: a step (or reset) entered while another thread's step
runs on the same VectorEnv raises RuntimeError at once instead of racing on the envs, and the
VectorEnv stays usable; separate VectorEnvs step in parallel."""

import threading

import numpy as np
import pytest

import dronerl

N = 16  # enough envs that a step (GIL released) lasts long enough to be overlapped


def hammer(venv, steps, errors, barrier):
    barrier.wait()
    actions = np.zeros(venv.num_envs, dtype=np.int64)
    for _ in range(steps):
        try:
            venv.step(actions)
        except RuntimeError as e:
            errors.append(str(e))


def test_step_from_two_threads_raises_runtime_error(smoke_config):
    venv = dronerl.VectorEnv(N, config=smoke_config)
    venv.reset(seed=1)
    errors, barrier = [], threading.Barrier(2)
    threads = [threading.Thread(target=hammer, args=(venv, 300, errors, barrier)) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors, "two threads stepped one VectorEnv at once and neither was refused"
    assert "another thread" in errors[0]
    # Still whole: one thread steps and resets it as before.
    obs, *_ = venv.step(np.zeros(N, dtype=np.int64))
    assert obs.shape == (N, 12) and np.isfinite(obs).all()
    obs, _ = venv.reset(seed=1)
    np.testing.assert_array_equal(obs, dronerl.VectorEnv(N, config=smoke_config).reset(seed=1)[0])


def test_two_vector_envs_step_in_parallel(smoke_config):
    envs = [dronerl.VectorEnv(4, config=smoke_config) for _ in range(2)]
    for e in envs:
        e.reset(seed=2)
    errors, barrier = [], threading.Barrier(2)
    threads = [threading.Thread(target=hammer, args=(e, 100, errors, barrier)) for e in envs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
