"""Shared fixtures: the CLI executable (the independent C++ reference) and repository paths."""

import csv
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("ECODRIVE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
QUICK_CONFIG = str(SOURCE_DIR / "configs" / "quick_train.yaml")


@pytest.fixture(scope="session")
def ecodrive_bin():
    path = os.environ.get("ECODRIVE_BIN", str(SOURCE_DIR / "build" / "bin" / "ecodrive"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"the ecodrive executable {path} is missing (build it, or set ECODRIVE_BIN)")
    return path


def run_cli(ecodrive_bin, *args):
    """Runs the CLI, failing the test with its stderr if it fails."""
    done = subprocess.run([ecodrive_bin, *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    assert done.returncode == 0, f"ecodrive {' '.join(map(str, args))} failed:\n{done.stderr}"
    return done.stdout


def policy_controller(certified):
    """The first registered controller that drives an exported policy, certified or not: what
    `ecodrive simulate --controller` runs for a VecEnv(certified=...) driven by that policy."""
    import ecodrive

    return next(d.name for d in ecodrive.controllers() if d.needs_policy and d.certified == certified)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
