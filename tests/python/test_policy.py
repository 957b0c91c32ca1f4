"""Policy: a real checkpoint's greedy actions fly the same flights as `dronerl eval` (the C++
PolicyAgent), a recurrent one's too with its state carried; batched and single calls agree;
logits and actions agree; bad input is refused."""

import csv
import os
import subprocess

import numpy as np
import pytest

import dronerl

ROUTES = 20


def test_policy_flies_as_the_cpp_agent(checkpoint, bin_dir, tmp_path):
    table = tmp_path / "routes.csv"
    subprocess.run([os.path.join(bin_dir, "dronerl"), "eval", "--agent", "policy", "--checkpoint",
                    checkpoint, "--routes", "eval", "--count", str(ROUTES), "--local", "--json",
                    str(tmp_path / "eval.json"), "--csv", str(table)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
    expected = {int(row["route"]): row for row in csv.DictReader(open(table))}
    policy = dronerl.Policy.load(checkpoint)
    config = tmp_path / "config.yaml"
    config.write_text(policy.config_yaml())  # the world the checkpoint was trained in
    env = dronerl.make_env(str(config))
    outcomes = set()
    for route in range(ROUTES):
        obs, _ = env.reset(options={"route": route, "route_set": "eval"})
        steps = 0
        while True:
            obs, _, terminated, truncated, info = env.step(policy.act(obs))
            steps += 1
            if terminated or truncated:
                break
        row = expected[route]
        assert info["outcome"] == row["outcome"], f"route {route}"
        assert steps == int(row["steps"]), f"route {route}"
        assert f"{info['episode']['flight_time_s']:.3f}" == row["flight_time_s"]
        outcomes.add(info["outcome"])
    assert len(outcomes) >= 1


def test_a_recurrent_policy_flies_as_the_cpp_agent_with_its_state(recurrent_checkpoint, bin_dir,
                                                                 tmp_path):
    routes = 50
    table = tmp_path / "routes.csv"
    subprocess.run([os.path.join(bin_dir, "dronerl"), "eval", "--agent", "policy", "--checkpoint",
                    recurrent_checkpoint, "--routes", "eval", "--count", str(routes), "--local",
                    "--csv", str(table)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
    expected = {int(row["route"]): row for row in csv.DictReader(open(table))}
    policy = dronerl.Policy.load(recurrent_checkpoint)
    assert policy.state_size == 16
    with pytest.raises(ValueError, match="recurrent"):
        policy.act(np.zeros(policy.observation_size, dtype=np.float32))
    config = tmp_path / "config.yaml"
    config.write_text(policy.config_yaml())
    env = dronerl.make_env(str(config))
    for route in range(routes):
        obs, _ = env.reset(options={"route": route, "route_set": "eval"})
        state = policy.initial_state()
        steps = 0
        while True:
            passed, before = state, state.copy()
            action, state = policy.act(obs, passed)
            assert np.array_equal(passed, before), "the state passed in is left as it was"
            obs, _, terminated, truncated, info = env.step(action)
            steps += 1
            if terminated or truncated:
                break
        row = expected[route]
        assert info["outcome"] == row["outcome"], f"route {route}"
        assert steps == int(row["steps"]), f"route {route}"
    # A batch of rows steps each row's state as one row alone does.
    obs = np.stack([env.reset(options={"route": r, "route_set": "eval"})[0] for r in range(4)])
    states = np.random.default_rng(0).uniform(-0.5, 0.5, (4, 16)).astype(np.float32)
    actions, next_states = policy.act(obs, states)
    for i in range(4):
        a, s = policy.act(obs[i], states[i])
        assert a == actions[i] and np.array_equal(s, next_states[i])
    with pytest.raises(ValueError, match="state must have shape"):
        policy.act(obs, np.zeros((3, 16), dtype=np.float32))


def test_batched_equals_single(checkpoint, smoke_config):
    policy = dronerl.Policy.load(checkpoint)
    assert (policy.observation_size, policy.action_count) == (12, 6)
    venv = dronerl.VectorEnv(16, config=smoke_config)
    obs, _ = venv.reset(seed=5)
    rng = np.random.default_rng(2)
    rows = [obs]
    for _ in range(30):
        obs = venv.step(rng.integers(0, 6, size=16))[0]
        rows.append(obs)
    batch = np.concatenate(rows)
    actions = policy.act(batch)
    logits = policy.logits(batch)
    assert actions.shape == (len(batch),) and actions.dtype == np.int64
    assert logits.shape == (len(batch), 6) and logits.dtype == np.float32
    np.testing.assert_array_equal(actions, np.argmax(logits, axis=1))
    for i in range(0, len(batch), 37):
        assert policy.act(batch[i]) == actions[i]
        np.testing.assert_array_equal(policy.logits(batch[i]), logits[i])  # row-exact
    assert isinstance(policy.act(batch[0]), int)
    assert len(set(actions.tolist())) > 1  # the policy is not constant on these states


def test_bad_input(checkpoint, tmp_path):
    policy = dronerl.Policy.load(checkpoint)
    for bad in (np.zeros(11), np.zeros((2, 13)), np.zeros((2, 3, 12))):
        with pytest.raises(ValueError, match=r"shape \(12,\)"):
            policy.act(bad)
        with pytest.raises(ValueError, match=r"shape \(12,\)"):
            policy.logits(bad)
    with pytest.raises(ValueError, match="cannot open"):
        dronerl.Policy.load(tmp_path / "missing.pb")
    torn = tmp_path / "torn.pb"
    torn.write_bytes(open(checkpoint, "rb").read()[:-40])
    with pytest.raises(ValueError, match="torn.pb"):
        dronerl.Policy.load(torn)
    with pytest.raises(ValueError, match="path"):
        dronerl.Policy.load(3)


def test_a_non_finite_observation_raises(checkpoint):
    """A NaN or an infinity in any row has no action: ValueError naming the row and the float
    (before, a NaN observation gave action 0 silently)."""
    policy = dronerl.Policy.load(checkpoint)
    for bad in (np.nan, np.inf, -np.inf):
        obs = np.zeros((3, 12), dtype=np.float32)
        obs[2, 5] = bad
        with pytest.raises(ValueError, match="row 2, float 5 is"):
            policy.act(obs)
        with pytest.raises(ValueError, match="row 2, float 5 is"):
            policy.logits(obs)
        with pytest.raises(ValueError, match="row 0, float 5 is"):
            policy.act(obs[2])
