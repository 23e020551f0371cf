"""The examples run: the certification loop written in Python equals VecEnv(certified=True),
and the Python TD3 trains for a few episodes and exports a policy the C++ CLI runs."""

import sys

import numpy as np
import torch

import ecodrive
from conftest import QUICK_CONFIG, SOURCE_DIR, policy_controller, read_csv, run_cli

sys.path.insert(0, str(SOURCE_DIR / "python" / "examples"))

import filter_your_own_controller  # noqa: E402
import td3_certified  # noqa: E402


def test_filter_your_own_controller_equals_the_certified_vec_env():
    stats = filter_your_own_controller.run(ecodrive.load_config(QUICK_CONFIG), num_envs=3, episodes=2)
    assert stats["same_as_certified_vec_env"]
    assert sum(stats["statuses"].values()) == stats["steps"] == 3 * 2 * 40
    assert stats["statuses"].get("certified", 0) > 0.9 * stats["steps"]
    assert stats["violations"] == 0 and stats["collisions"] == 0


def test_filter_your_own_controller_on_the_default_config():
    """The embedded defaults (N = 50, the safe formulation, 300-step episodes): the loop in
    Python, which passes the CAV speed, applies exactly what VecEnv(certified=True) applies."""
    config = ecodrive.load_config(None)
    stats = filter_your_own_controller.run(config, num_envs=2, episodes=1)
    assert stats["same_as_certified_vec_env"] is True
    assert sum(stats["statuses"].values()) == stats["steps"] == 2 * config["world.episode_steps"]
    assert stats["collisions"] == 0


def test_td3_example_trains_and_exports_a_policy_the_cli_runs(ecodrive_bin, tmp_path):
    torch.set_num_threads(1)
    config = ecodrive.load_config(QUICK_CONFIG)
    summary = td3_certified.train(config, episodes=4, num_envs=2, out_dir=tmp_path / "run", log=None)
    assert summary["episodes"] == 4 and summary["transitions"] == 4 * 40
    # one update per stored transition from the vectorised step on which the buffer holds the warm-up
    assert summary["updates"] == summary["transitions"] - config["td3.warmup_transitions"] + 2
    curve = read_csv(tmp_path / "run" / "learning_curve.csv")
    assert len(curve) == 4 and all(int(r["violations"]) == 0 for r in curve)
    run_cli(ecodrive_bin, "simulate", QUICK_CONFIG, "--controller", policy_controller(certified=True), "--policy",
            summary["policy"], "--out", tmp_path / "traj.csv")
    rows = read_csv(tmp_path / "traj.csv")
    policy = ecodrive.load_policy(summary["policy"])
    assert policy.obs_dim == 5 and policy.action_max == config["td3.action_max"]
    first = rows[0]
    obs = np.array([[float(first["s_p"]) - float(first["s_c"]), float(first["s_c"]) - float(first["s_h"]),
                     float(first["v_p"]) - float(first["v_c"]), float(first["v_c"]), float(first["v_h"])]])
    with torch.no_grad():
        u = policy(torch.as_tensor(obs, dtype=torch.float32))[0, 0].item()
    np.testing.assert_allclose(u, float(first["u_rl"]), rtol=1e-6, atol=1e-7)
