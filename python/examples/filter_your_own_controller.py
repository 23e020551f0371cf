#!/usr/bin/env python3
"""Filter your own controller: a hand-written adaptive-cruise controller whose every action
is certified by ecodrive's tube MPC before it reaches the car.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/filter_your_own_controller.py \
        --config configs/quick_train.yaml --episodes 4

Each step: read the measured car-following states x(k), the PV acceleration predictions and
the CAV speed v_c from the environment, ask the controller for u, certify u with
ecodrive.Certifier (one row per env, each env's plan kept across steps), apply the certified
u_s. The same loop is what
VecEnv(certified=True) does inside C++; the script checks that both give the same actions.
"""

import argparse

import numpy as np

import ecodrive


def split_observation(obs):
    """(s_pc m, v_p - v_c m/s, v_c m/s) from the raw observation: [s_pc, s_ch, v_p - v_c, v_c,
    v_h] in scenario C, [s_pc, v_p - v_c, v_c] in scenarios A and B."""
    if obs.shape[1] == 5:
        return obs[:, 0], obs[:, 2], obs[:, 3]
    return obs[:, 0], obs[:, 1], obs[:, 2]


def my_controller(obs, time_gap=1.0, standstill=5.0):
    """A constant-time-gap ACC: drive the gap to standstill + time_gap * v_c, damp the
    relative speed. Aggressive on purpose (short gap), so the certifier has something to
    correct."""
    s_pc, dv, v_c = split_observation(obs)
    return 0.45 * (s_pc - standstill - time_gap * v_c) + 0.9 * dv


def run(config, num_envs=4, episodes=4, seed=None):
    """Drives `episodes` episodes per env; returns the statistics and whether the hand-made
    certification loop applied exactly the actions VecEnv(certified=True) applies."""
    env = ecodrive.VecEnv(config, num_envs, seed=seed, certified=False, terminate_on_collision=False)
    reference = ecodrive.VecEnv(config, num_envs, seed=seed, certified=True)
    certifier = ecodrive.Certifier(config, num_envs=num_envs)
    obs, _ = env.reset()
    ref_obs, _ = reference.reset()
    finished, steps, correction, identical = 0, 0, 0.0, True
    counts = {}
    energies, violations, collisions = [], 0, 0
    while finished < episodes * num_envs:
        u = my_controller(obs)
        x = env.car_following_states()  # measured x(k) = [x1 m, x2 m/s]
        a_pred = env.leader_predictions()  # a_p(0..N-1 | k), what the certifier needs
        v_c = split_observation(obs)[2]  # the CAV speed: the stop row, standstill preview, brake backup
        u_safe, status, _ = certifier.certify(x, u, a_pred, v_c=v_c)
        obs, reward, terminated, truncated, info = env.step(u_safe)
        # The built-in certified environment, driven by the same controller.
        ref_obs, _, _, _, ref_info = reference.step(my_controller(ref_obs))
        stepped = ~info["reset"]
        identical &= bool(np.array_equal(info["u_safe"][stepped], ref_info["u_safe"][stepped]))
        for e in np.flatnonzero(info["reset"]):
            certifier.reset(e)  # a new episode: forget env e's plan
        for s in status[stepped]:
            counts[s] = counts.get(s, 0) + 1
        steps += int(stepped.sum())
        correction += float(np.sum(np.abs(u_safe - u)[stepped]))
        violations += int(info["violation"].sum())
        collisions += int(info["collision"].sum())
        done = info["episode_done"]
        finished += int(done.sum())
        energies += list(info["episode_holistic_kj_per_km"][done])
    return {"steps": steps, "statuses": counts, "mean_abs_correction_mps2": correction / max(steps, 1),
            "violations": violations, "collisions": collisions,
            "mean_holistic_kj_per_km": float(np.mean(energies)), "same_as_certified_vec_env": identical}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", default=None, help="experiment YAML (default: the embedded defaults)")
    p.add_argument("--set", action="append", default=[], help="override key=value (repeatable)")
    p.add_argument("--num-envs", type=int, default=4)
    p.add_argument("--episodes", type=int, default=4, help="episodes per env")
    args = p.parse_args()
    stats = run(ecodrive.load_config(args.config, args.set), args.num_envs, args.episodes)
    for k, v in stats.items():
        print(f"{k}: {v}")


if __name__ == "__main__":
    main()
