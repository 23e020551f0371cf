"""The gymnasium registration (gymnasium is not a Debian package: skipped where it is absent)."""

import numpy as np
import pytest

from conftest import QUICK_CONFIG

gymnasium = pytest.importorskip("gymnasium")

import ecodrive  # noqa: E402


def test_make_vec_builds_the_certified_env():
    env = gymnasium.make_vec("ecodrive/EcoDrive-v0", num_envs=2, vectorization_mode="vector_entry_point",
                             config=QUICK_CONFIG)
    obs, info = env.reset(seed=3)
    assert obs.shape == (2, 5) and env.action_space.shape == (2,)
    assert isinstance(env.single_observation_space, gymnasium.spaces.Box)
    assert env.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    reference = ecodrive.VecEnv(QUICK_CONFIG, 2, seed=3)
    np.testing.assert_array_equal(obs, reference.reset()[0])
