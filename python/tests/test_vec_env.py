"""ecodrive.VecEnv against the C++ world (`ecodrive simulate`), step for step, its auto-reset
conventions and its input checks."""

import numpy as np
import pytest
import torch

import ecodrive
from conftest import QUICK_CONFIG, policy_controller, read_csv, run_cli

LONG = ["world.episode_steps=150"]  # covers stop-and-go phases of the leader


def column(rows, name):
    return np.array([float(r[name]) for r in rows])


def obs_from_trajectory(rows):
    """The SPEC §7 observation (C) from the trajectory's positions and speeds at step k."""
    s_p, s_c, s_h = (column(rows, n) for n in ("s_p", "s_c", "s_h"))
    v_p, v_c, v_h = (column(rows, n) for n in ("v_p", "v_c", "v_h"))
    return np.column_stack([s_p - s_c, s_c - s_h, v_p - v_c, v_c, v_h])


def simulate_reset(config):
    """The reset of `ecodrive simulate` without --case / --hdv-T."""
    return {"profile_index": 0, "time_headway": config["world.idm.time_headway"]}


def close(a, b):
    np.testing.assert_allclose(a, b, rtol=2e-8, atol=2e-8)  # the trajectory CSV has 10 digits


def compare_step(rows, k, obs_before, info, reward):
    r = rows[k]
    close(obs_before, obs_from_trajectory([r])[0])
    close(reward[0], float(r["reward"]))
    for ours, theirs in (("r_c", "r_c"), ("r_h", "r_h"), ("r_t", "r_t"), ("r_s", "r_s"), ("u_applied", "u_c"),
                         ("a_h", "a_h"), ("a_p", "a_p"), ("power_c_W", "P_c_W"), ("power_h_W", "P_h_W"),
                         ("gap_pc", "gap_pc"), ("gap_ch", "gap_ch"), ("T_true", "T_true")):
        close(info[ours][0], float(r[theirs]))
    close(info["x_before"][0], [float(r["x1"]), float(r["x2"])])
    assert bool(info["collision"][0]) == (r["collision"] == "1")
    assert info["k"][0] == int(r["k"])
    if k + 1 < len(rows):  # T_hat of the trajectory is the estimate the controller saw at k
        close(info["T_hat"][0], float(rows[k + 1]["T_hat"]))


class LinearPolicy(torch.nn.Module):
    """A fixed raw-state policy (no training needed): u_L = 3 tanh(0.15 (s_pc - 18) + 0.5 (v_p - v_c))."""

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        return 3.0 * torch.tanh(0.15 * (state[:, 0:1] - 18.0) + 0.5 * state[:, 2:3])


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("policy") / "linear.pt"
    ecodrive.save_policy(LinearPolicy(), path, obs_dim=5, action_max=3.0, algorithm="test")
    return path


def test_uncertified_env_equals_the_cpp_world(ecodrive_bin, tmp_path, policy_file):
    config = ecodrive.load_config(QUICK_CONFIG, overrides=LONG)
    run_cli(ecodrive_bin, "simulate", QUICK_CONFIG, *sum((["--set", o] for o in LONG), []), "--controller",
            policy_controller(certified=False), "--policy", policy_file, "--out", tmp_path / "rl.csv")
    rows = read_csv(tmp_path / "rl.csv")
    assert len(rows) == 150
    policy = ecodrive.load_policy(policy_file)
    env = ecodrive.VecEnv(config, num_envs=1, certified=False, terminate_on_collision=False)
    obs, info = env.reset(options=simulate_reset(config))
    for k, r in enumerate(rows):
        before = obs.copy()
        with torch.no_grad():
            u = policy(torch.as_tensor(obs, dtype=torch.float32))[:, 0].double().numpy()
        obs, reward, terminated, truncated, info = env.step(u)
        compare_step(rows, k, before[0], info, reward)
        close(info["u_safe"][0], float(r["u_cmd"]))
        assert info["status"][0] == -1
        assert not terminated[0]
        assert truncated[0] == (k == len(rows) - 1)
    assert info["episode_done"][0] and info["episode_steps"][0] == 150


def test_certified_env_equals_the_cpp_certified_controller(ecodrive_bin, tmp_path, policy_file):
    config = ecodrive.load_config(QUICK_CONFIG, overrides=LONG)
    run_cli(ecodrive_bin, "simulate", QUICK_CONFIG, *sum((["--set", o] for o in LONG), []), "--controller",
            policy_controller(certified=True), "--policy", policy_file, "--out", tmp_path / "rmpc_rl.csv")
    rows = read_csv(tmp_path / "rmpc_rl.csv")
    policy = ecodrive.load_policy(policy_file)
    env = ecodrive.VecEnv(config, num_envs=1, certified=True)
    obs, info = env.reset(options=simulate_reset(config))
    statuses = set()
    for k, r in enumerate(rows):
        before = obs.copy()
        with torch.no_grad():
            u_rl = policy(torch.as_tensor(obs, dtype=torch.float32))[:, 0].double().numpy()
        close(u_rl[0], float(r["u_rl"]))  # the C++ simulator evaluated the same exported policy
        obs, reward, terminated, truncated, info = env.step(u_rl)
        compare_step(rows, k, before[0], info, reward)
        close(info["u_safe"][0], float(r["u_cmd"]))
        assert env.statuses(info)[0] == r["status"]
        statuses.add(r["status"])
        assert config["mpc.u_min"] <= info["u_safe"][0] <= config["mpc.u_max"]
    assert "certified" in statuses
    assert np.any(np.abs(column(rows, "u_cmd") - column(rows, "u_rl")) > 1e-3)  # certification changed actions


def drive(env, steps, policy):
    """Per env, the transitions that stepped the world (reset steps left out)."""
    obs, _ = env.reset()
    per_env = [[] for _ in range(env.num_envs)]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        for e in range(env.num_envs):
            if not info["reset"][e]:
                per_env[e].append((info["k"][e], reward[e], info["u_safe"][e], info["x_after"][e].copy(),
                                   info["status"][e], bool(truncated[e])))
    return per_env


def test_next_step_and_same_step_autoreset_give_the_same_episodes():
    config = ecodrive.load_config(QUICK_CONFIG)  # 40-step episodes

    def policy(obs):
        return np.clip(0.2 * (obs[:, 0] - 18.0) + 0.6 * obs[:, 2], -3.0, 3.0)

    nxt = drive(ecodrive.VecEnv(config, 3, seed=4, autoreset_mode="next_step"), 130, policy)
    same = drive(ecodrive.VecEnv(config, 3, seed=4, autoreset_mode="same_step"), 130, policy)
    for e in range(3):
        assert sum(t[5] for t in nxt[e]) >= 3  # three episodes ended
        n = len(nxt[e])
        assert n == 130 - 3  # one held step per ended episode
        for a, b in zip(nxt[e], same[e][:n]):
            assert a[0] == b[0] and a[4] == b[4] and a[5] == b[5]
            assert a[1] == b[1] and a[2] == b[2] and np.array_equal(a[3], b[3])  # bitwise


def test_next_step_reset_returns_the_reset_state():
    config = ecodrive.load_config(QUICK_CONFIG)
    env = ecodrive.VecEnv(config, 2)
    same = ecodrive.VecEnv(config, 2, autoreset_mode="same_step")
    obs, _ = env.reset()
    same.reset()
    u = np.zeros(2)
    for k in range(40):
        obs, reward, terminated, truncated, info = env.step(u)
        _, _, _, s_truncated, s_info = same.step(u)
    assert truncated.all() and s_truncated.all() and info["episode_done"].all()
    np.testing.assert_array_equal(obs, s_info["final_obs"])  # the final observation
    final_return = info["episode_return"].copy()
    obs, reward, terminated, truncated, info = env.step(np.array([np.nan, 1.0]))  # actions ignored
    assert info["reset"].all() and not terminated.any() and not truncated.any()
    assert np.all(reward == 0.0) and np.all(info["k"] == 0) and np.all(np.isnan(info["u_safe"]))
    np.testing.assert_allclose(obs[:, 0], config["world.initial.gap_pc"])
    np.testing.assert_allclose(obs[:, 1], config["world.initial.gap_ch"])
    assert not info["episode_done"].any() and np.all(np.isfinite(final_return))
    obs, reward, _, _, info = env.step(u)
    assert not info["reset"].any() and np.all(info["k"] == 0) and np.all(reward != 0.0)


def test_seeds_spaces_and_info_layout():
    config = ecodrive.load_config(QUICK_CONFIG)
    a = ecodrive.VecEnv(config, 4)
    b = ecodrive.VecEnv(config, 4, seed=config["seed"])
    c = ecodrive.VecEnv(config, 4, seed=99)
    u = np.linspace(-1.0, 1.0, 4)
    for env in (a, b, c):
        env.reset()
    for _ in range(10):
        oa, ra, *_ = a.step(u)
        ob, rb, *_ = b.step(u)
        oc, rc, *_ = c.step(u)
    np.testing.assert_array_equal(oa, ob)
    assert not np.array_equal(ra, rc)
    a.reset(seed=99)
    c.reset(seed=99)
    np.testing.assert_array_equal(a.step(u)[0], c.step(u)[0])
    assert a.observation_space.shape == (4, 5) and a.single_observation_space.shape == (5,)
    assert a.action_space.shape == (4,)
    assert a.single_action_space.low[0] == config["mpc.u_min"] and a.single_action_space.high[0] == config["mpc.u_max"]
    obs, info = a.reset()
    assert obs.shape == (4, 5) and obs.dtype == np.float64
    assert set(a.info_fields) >= {"u_safe", "status", "r_c", "r_h", "r_t", "r_s", "power_c_W", "T_hat", "collision",
                                  "violation", "episode_energy_c_J"}
    _, _, _, _, info2 = a.step(u)
    assert info2 is info and info["x_after"].shape == (4, 2)  # preallocated arrays, rewritten in place
    assert a.status_names == ecodrive.certification_status_names()
    b_env = ecodrive.VecEnv(ecodrive.load_config(QUICK_CONFIG, overrides=["world.scenario=B"]), 2)
    assert b_env.observation_space.shape == (2, 3) and b_env.reset()[0].shape == (2, 3)


def test_bad_inputs_raise_clear_errors():
    config = ecodrive.load_config(QUICK_CONFIG)
    env = ecodrive.VecEnv(config, 3)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3))
    env.reset()
    with pytest.raises(ValueError, match=r"actions: expected shape \(3,\)"):
        env.step(np.zeros(4))
    with pytest.raises(ValueError, match=r"actions: expected shape \(3,\)"):
        env.step(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="env 1 is not finite"):
        env.step(np.array([0.0, np.nan, 0.0]))
    env.step(np.zeros((3, 1)))  # a column of actions is fine
    with pytest.raises(ValueError, match="unknown key 'gap'"):
        env.reset(options={"gap": 3.0})
    with pytest.raises(ValueError, match="one per env"):
        env.reset(options={"time_headway": [1.0, 2.0]})
    with pytest.raises(ValueError, match="num_envs"):
        ecodrive.VecEnv(config, 0)
    with pytest.raises(ValueError, match="autoreset_mode"):
        ecodrive.VecEnv(config, 1, autoreset_mode="never")
    with pytest.raises(ecodrive.ConfigError, match="world.scenario"):
        ecodrive.VecEnv(ecodrive.load_config(QUICK_CONFIG, overrides=["world.scenario=A"]), 1)
    with pytest.raises(TypeError, match="config"):
        ecodrive.VecEnv(42, 1)


def test_full_throttle_collides_uncertified_and_is_kept_safe_certified():
    config = ecodrive.load_config(QUICK_CONFIG)
    env = ecodrive.VecEnv(config, 1, certified=False)  # the rl baseline: a collision ends the episode
    env.reset()
    for _ in range(40):
        _, reward, terminated, truncated, info = env.step(np.array([3.0]))
        if terminated[0]:
            break
    assert terminated[0] and not truncated[0] and info["collision"][0]
    assert reward[0] == config["world.reward.collision_penalty"]
    assert env.step(np.array([0.0]))[4]["reset"][0]
    certified = ecodrive.VecEnv(config, 1, certified=True)
    certified.reset()
    for _ in range(40):
        _, _, terminated, _, info = certified.step(np.array([3.0]))
        assert not terminated[0] and not info["collision"][0] and not info["violation"][0]
        assert info["u_safe"][0] < 3.0
