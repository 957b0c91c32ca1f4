"""Shared fixtures of the Python tests: where the tree and the programs are, and a real
checkpoint trained by `dronerl train --serial` on the smoke config (a few seconds)."""

import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("DRONERL_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "../..")))
BIN_DIR = os.environ.get("DRONERL_BIN_DIR", os.path.join(SOURCE_DIR, "build", "bin"))
SMOKE = os.path.join(SOURCE_DIR, "configs", "smoke.yaml")

import dronerl  # noqa: E402  (PYTHONPATH=build/python, set by ctest)


@pytest.fixture(scope="session")
def smoke_config():
    return SMOKE


@pytest.fixture(scope="session")
def bin_dir():
    return BIN_DIR


@pytest.fixture(scope="session")
def checkpoint(tmp_path_factory):
    """The newest checkpoint of a short real training run on the smoke config."""
    run = tmp_path_factory.mktemp("train")
    subprocess.run([os.path.join(BIN_DIR, "dronerl"), "train", "--serial", "--config", SMOKE,
                    "--run-dir", str(run), "--set", "train.total_env_steps=8000"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
    pbs = sorted((run / "checkpoints").glob("checkpoint-*.pb"), key=lambda p: int(p.stem.split("-")[1]))
    assert pbs, "training wrote no checkpoint"
    return str(pbs[-1])


@pytest.fixture(scope="session")
def recurrent_checkpoint(tmp_path_factory):
    """The newest checkpoint of a short real training run of a GRU policy on the smoke config."""
    run = tmp_path_factory.mktemp("train-gru")
    subprocess.run([os.path.join(BIN_DIR, "dronerl"), "train", "--serial", "--config", SMOKE,
                    "--run-dir", str(run), "--set", "train.total_env_steps=8000",
                    "--set", "network.hidden=[32]", "--set", "network.recurrent.kind=gru",
                    "--set", "network.recurrent.size=16"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
    pbs = sorted((run / "checkpoints").glob("checkpoint-*.pb"), key=lambda p: int(p.stem.split("-")[1]))
    assert pbs, "training wrote no checkpoint"
    return str(pbs[-1])
