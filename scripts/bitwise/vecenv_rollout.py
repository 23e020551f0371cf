"""A certified ecodrive.VecEnv rollout driven by an exported policy, written as CSV with
round-trip exact numbers (repr): the Python leg of scripts/check_bitwise.sh.

    vecenv_rollout.py CONFIG POLICY OUT.csv [--steps N] [--envs E] [--set key=value ...]

One row per (step, env): the observation the policy saw, u_L, the applied u_safe, the reward,
terminated/truncated and the certification status code."""

import argparse
import csv

import torch

import ecodrive


def main():
    p = argparse.ArgumentParser()
    p.add_argument("config")
    p.add_argument("policy")
    p.add_argument("out")
    p.add_argument("--steps", type=int, default=400)  # > world.episode_steps: covers an auto-reset
    p.add_argument("--envs", type=int, default=2)
    p.add_argument("--set", dest="overrides", action="append", default=[])
    a = p.parse_args()

    torch.set_num_threads(1)
    config = ecodrive.load_config(a.config, overrides=a.overrides)
    env = ecodrive.VecEnv(config, num_envs=a.envs, certified=True)
    policy = ecodrive.load_policy(a.policy)
    obs, _ = env.reset()
    dim = env.observation_dim
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["step", "env"] + [f"obs{i}" for i in range(dim)] +
                   ["u_L", "u_safe", "reward", "terminated", "truncated", "status"])
        for k in range(a.steps):
            with torch.no_grad():
                u = policy(torch.as_tensor(obs, dtype=torch.float32))[:, 0].double().numpy()
            next_obs, reward, terminated, truncated, info = env.step(u)
            for e in range(a.envs):
                w.writerow([k, e] + [repr(float(x)) for x in obs[e]] +
                           [repr(float(u[e])), repr(float(info["u_safe"][e])), repr(float(reward[e])),
                            int(terminated[e]), int(truncated[e]), int(info["status"][e])])
            obs = next_obs.copy()


if __name__ == "__main__":
    main()
