"""dronerl.status: a real learner process answers by run directory and by endpoint, while a
real worker trains; bad arguments raise ValueError, a silent endpoint TimeoutError."""

import json
import os
import socket
import subprocess
import time

import pytest

import dronerl


def wait_for(predicate, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture
def learner(tmp_path, bin_dir, smoke_config):
    run = tmp_path / "run"
    proc = subprocess.Popen([os.path.join(bin_dir, "dronerl-learner"), "--config", smoke_config,
                             "--run-dir", str(run), "--set", "train.total_env_steps=100000000",
                             "--set", "train.max_wall_s=60"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(lambda: (run / "endpoints.json").exists(), 30, "endpoints.json")
        yield run
    finally:
        proc.kill()
        proc.wait()


def test_status_of_a_running_learner(learner, bin_dir):
    first = dronerl.status(learner)
    assert first["state"] == "waiting_for_workers"
    endpoint = json.load(open(learner / "endpoints.json"))["status"]
    worker = subprocess.Popen([os.path.join(bin_dir, "dronerl-worker"), "--learner",
                               json.load(open(learner / "endpoints.json"))["control"], "--envs", "2"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        s = wait_for(lambda: (lambda s: s if int(s.get("env_steps", 0)) > 0 else None)(
            dronerl.status(endpoint)), 30, "env steps")
        assert s["state"] == "training"
        assert s["workers_alive"] == 1
    finally:
        worker.kill()
        worker.wait()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="neither an endpoint"):
        dronerl.status(str(tmp_path / "nowhere"))
    with pytest.raises(ValueError, match="endpoints.json"):
        dronerl.status(tmp_path)  # a directory, but no learner's
    with pytest.raises(ValueError, match="endpoint"):
        dronerl.status(5)
    with pytest.raises(ValueError, match="timeout_s"):
        dronerl.status("tcp://127.0.0.1:1", timeout_s=0)
    with pytest.raises(TimeoutError, match="127.0.0.1"):
        dronerl.status(f"tcp://127.0.0.1:{free_port()}", timeout_s=0.2)
