#!/usr/bin/env python3
"""TD3 in the CleanRL style (one file, plain PyTorch), trained against
ecodrive.VecEnv(certified=True): every exploring action is certified by the tube MPC before
it is applied, as `ecodrive train` does with train.algorithm = rmpc_rl.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/td3_certified.py \
        --config configs/paper_rmpc_rl.yaml --episodes 500 --out runs/python_td3
    build/bin/ecodrive evaluate configs/eval_paper.yaml --out eval_py \
        --policy python_td3=runs/python_td3/policy.pt

Hyperparameters come from the config's td3 section (paper values in paper_rmpc_rl.yaml):
network sizes, learning rates, gamma, soft target rate, policy delay, target smoothing
noise, exploration std initial * decay^episode, replay capacity, warm-up, batch size, one
update per stored transition; observations are normalised by td3.observation_offset/scale
inside the actor, so the exported policy takes raw states like the C++ trainer's. The
stored action is train.stored_action (u_L: the actor's action; u_s: the certified one).
Writes OUT/learning_curve.csv (one row per episode) and OUT/policy.pt (TorchScript, the
`ecodrive export` format).
"""

import argparse
import csv
import os
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

import ecodrive


class Actor(nn.Module):
    """Raw state -> u_L in [-action_max, action_max] m/s^2 (normalisation inside)."""

    def __init__(self, obs_dim, hidden, action_max, offset, scale):
        super().__init__()
        sizes = [obs_dim] + list(hidden)
        self.hidden = nn.ModuleList(nn.Linear(a, b) for a, b in zip(sizes[:-1], sizes[1:]))
        self.out = nn.Linear(sizes[-1], 1)
        self.register_buffer("offset", torch.tensor(offset, dtype=torch.float32))
        self.register_buffer("scale", torch.tensor(scale, dtype=torch.float32))
        self.action_max = float(action_max)

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        x = (state - self.offset) / self.scale
        for layer in self.hidden:
            x = torch.relu(layer(x))
        return torch.tanh(self.out(x)) * self.action_max


class QNetwork(nn.Module):
    def __init__(self, obs_dim, hidden, offset, scale, action_max):
        super().__init__()
        sizes = [obs_dim + 1] + list(hidden)
        self.net = nn.Sequential(*[m for a, b in zip(sizes[:-1], sizes[1:]) for m in (nn.Linear(a, b), nn.ReLU())],
                                 nn.Linear(sizes[-1], 1))
        self.register_buffer("offset", torch.tensor(offset, dtype=torch.float32))
        self.register_buffer("scale", torch.tensor(scale, dtype=torch.float32))
        self.action_max = float(action_max)

    def forward(self, state, action):
        return self.net(torch.cat([(state - self.offset) / self.scale, action / self.action_max], 1))


class ReplayBuffer:
    def __init__(self, capacity, obs_dim, rng):
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.action = np.zeros((capacity, 1), np.float32)
        self.reward = np.zeros((capacity, 1), np.float32)
        self.done = np.zeros((capacity, 1), np.float32)
        self.capacity, self.size, self.pos, self.rng = capacity, 0, 0, rng

    def add(self, obs, action, reward, next_obs, terminated):
        for i in range(len(obs)):
            j = self.pos
            self.obs[j], self.action[j, 0], self.reward[j, 0] = obs[i], action[i], reward[i]
            self.next_obs[j], self.done[j, 0] = next_obs[i], terminated[i]
            self.pos = (self.pos + 1) % self.capacity
            self.size = min(self.size + 1, self.capacity)

    def sample(self, n):
        idx = self.rng.integers(0, self.size, n)
        return tuple(torch.as_tensor(a[idx]) for a in (self.obs, self.action, self.reward, self.next_obs, self.done))


def train(config, episodes, num_envs=1, seed=None, out_dir=None, log=print):
    """Trains for `episodes` finished episodes; returns a summary dict (and writes out_dir)."""
    td3, train_cfg = config["td3"], config["train"]
    seed = config["seed"] if seed is None else seed
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    env = ecodrive.VecEnv(config, num_envs, seed=seed, certified=True)
    dim, amax = env.observation_dim, float(td3["action_max"])
    keep = [0, 1, 2, 3, 4] if dim == 5 else [0, 2, 3]
    offset = [float(td3["observation_offset"][i]) for i in keep]
    scale = [float(td3["observation_scale"][i]) for i in keep]
    actor = Actor(dim, td3["hidden"], amax, offset, scale)
    actor_target = Actor(dim, td3["hidden"], amax, offset, scale)
    actor_target.load_state_dict(actor.state_dict())
    qf1, qf2 = (QNetwork(dim, td3["hidden"], offset, scale, amax) for _ in range(2))
    qf1_target, qf2_target = (QNetwork(dim, td3["hidden"], offset, scale, amax) for _ in range(2))
    qf1_target.load_state_dict(qf1.state_dict())
    qf2_target.load_state_dict(qf2.state_dict())
    q_optimizer = torch.optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=td3["critic_lr"])
    actor_optimizer = torch.optim.Adam(actor.parameters(), lr=td3["actor_lr"])
    rb = ReplayBuffer(int(td3["replay_capacity"]), dim, rng)
    gamma, tau, batch = float(td3["gamma"]), float(td3["target_rate"]), int(td3["batch_size"])
    store_safe = train_cfg["stored_action"] == "u_s"

    def update(step):
        obs_b, act_b, rew_b, next_b, done_b = rb.sample(batch)
        with torch.no_grad():
            noise = (torch.randn_like(act_b) * td3["target_noise"]).clamp(-td3["target_noise_clip"],
                                                                         td3["target_noise_clip"])
            next_a = (actor_target(next_b) + noise * amax).clamp(-amax, amax)
            q_next = torch.min(qf1_target(next_b, next_a), qf2_target(next_b, next_a))
            target = rew_b + gamma * (1.0 - done_b) * q_next
        q_loss = F.mse_loss(qf1(obs_b, act_b), target) + F.mse_loss(qf2(obs_b, act_b), target)
        q_optimizer.zero_grad()
        q_loss.backward()
        q_optimizer.step()
        if step % int(td3["policy_delay"]) == 0:
            actor_loss = -qf1(obs_b, actor(obs_b)).mean()
            actor_optimizer.zero_grad()
            actor_loss.backward()
            actor_optimizer.step()
            with torch.no_grad():
                for net, target_net in ((actor, actor_target), (qf1, qf1_target), (qf2, qf2_target)):
                    for p, tp in zip(net.parameters(), target_net.parameters()):
                        tp.mul_(1.0 - tau).add_(tau * p)

    curve = []
    started = np.arange(num_envs)  # episode index of each env's current episode (exploration decay)
    next_episode = num_envs
    fallbacks = np.zeros(num_envs, int)
    violations = np.zeros(num_envs, int)
    obs, _ = env.reset()
    updates = transitions = 0
    t0 = time.perf_counter()
    while len(curve) < episodes:
        with torch.no_grad():
            a = actor(torch.as_tensor(obs, dtype=torch.float32))[:, 0].numpy().astype(np.float64)
        sigma = td3["exploration_initial"] * td3["exploration_decay"] ** started
        a = np.clip(a + sigma * rng.standard_normal(num_envs), -amax, amax).astype(np.float32).astype(np.float64)
        next_obs, reward, terminated, truncated, info = env.step(a)
        stepped = ~info["reset"]  # next-step auto-reset: a reset step is not a transition
        stored = info["u_safe"] if store_safe else a
        rb.add(obs[stepped], stored[stepped], reward[stepped], next_obs[stepped], terminated[stepped])
        fallbacks += info["fallback"]
        violations += info["violation"]
        for _ in range(int(stepped.sum()) * int(td3["updates_per_transition"])):
            if rb.size >= int(td3["warmup_transitions"]):
                updates += 1
                update(updates)
        transitions += int(stepped.sum())
        for e in np.flatnonzero(info["episode_done"]):
            curve.append({"episode": int(started[e]), "env": int(e), "return": float(info["episode_return"][e]),
                          "holistic_kj_per_km": float(info["episode_holistic_kj_per_km"][e]),
                          "kj_per_km_c": float(info["episode_kj_per_km_c"][e]),
                          "kj_per_km_h": float(info["episode_kj_per_km_h"][e]),
                          "collisions": int(info["episode_collisions"][e]), "fallbacks": int(fallbacks[e]),
                          "violations": int(violations[e]), "wall_s": time.perf_counter() - t0})
            fallbacks[e] = violations[e] = 0
            started[e] = next_episode
            next_episode += 1
            if len(curve) % 10 == 0 and log:
                last = curve[-10:]
                log(f"episode {len(curve)}: return {np.mean([c['return'] for c in last]):.1f}, holistic "
                    f"{np.mean([c['holistic_kj_per_km'] for c in last]):.0f} kJ/km (last 10), "
                    f"{transitions / (time.perf_counter() - t0):.0f} transitions/s")
        obs = next_obs
    wall = time.perf_counter() - t0
    summary = {"episodes": len(curve), "transitions": transitions, "updates": updates, "wall_s": wall,
               "transitions_per_s": transitions / wall, "curve": curve}
    if out_dir:
        os.makedirs(out_dir, exist_ok=True)
        with open(os.path.join(out_dir, "learning_curve.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(curve[0]))
            w.writeheader()
            w.writerows(curve)
        ecodrive.save_policy(actor, os.path.join(out_dir, "policy.pt"), dim, amax, algorithm="python_td3_rmpc_rl")
        summary["policy"] = os.path.join(out_dir, "policy.pt")
    return summary


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", default=None, help="experiment YAML (default: the embedded defaults)")
    p.add_argument("--set", action="append", default=[], help="override key=value (repeatable)")
    p.add_argument("--episodes", type=int, default=None, help="default: train.episodes")
    p.add_argument("--num-envs", type=int, default=None, help="default: train.num_envs")
    p.add_argument("--seed", type=int, default=None, help="default: the config's seed")
    p.add_argument("--out", required=True, help="output directory (learning_curve.csv, policy.pt)")
    args = p.parse_args()
    torch.set_num_threads(1)
    config = ecodrive.load_config(args.config, args.set)
    s = train(config, args.episodes or config["train.episodes"], args.num_envs or config["train.num_envs"],
              args.seed, args.out)
    print(f"trained {s['episodes']} episodes, {s['transitions']} transitions, {s['updates']} updates in "
          f"{s['wall_s']:.1f} s ({s['transitions_per_s']:.0f} transitions/s); policy {s['policy']}")


if __name__ == "__main__":
    main()
