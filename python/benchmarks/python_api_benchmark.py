#!/usr/bin/env python3
"""Speed of the Python API against its C++ counterparts, measured in one process: each round
times the Python call and the same C++ work through the extension's private timing hooks
(no Python wrapper, no numpy conversions), so that both see the same machine. Reported: the
median over rounds of the CPU time per call, and the median of the per-round ratios.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/python_api_benchmark.py

Calls: VecEnv.step at E = 64 certified / uncertified (references VecEnv::Step and, for the
uncertified step, VecWorld::Step alone), and Certifier.certify on a batch of 64 independent
rows (reference Certifier::CertifyBatch with fresh states). Default config, mpc.threads = 1;
the same configs, actions and states as benchmarks/vec_env_benchmark.cc, which measures the
C++ side in its own process.
"""

import time

import numpy as np

import ecodrive

E = 64
ROUNDS = 9


def cpu_us(fn, calls):
    """CPU µs per call of fn over `calls` calls."""
    c0 = time.process_time()
    for _ in range(calls):
        fn()
    return (time.process_time() - c0) / calls * 1e6


def paired(name, python_call, references, calls):
    """Alternates the Python call with each C++ reference (a function of `calls` returning CPU µs
    per call) for ROUNDS rounds; prints medians and the median per-round ratio."""
    python_call()  # warm
    for ref in references.values():
        ref(1)
    times = {"python": []}
    times.update({k: [] for k in references})
    for r in range(ROUNDS):
        # Which side runs first alternates: each warms the caches for the other.
        if r % 2 == 0:
            times["python"].append(cpu_us(python_call, calls))
        for k, ref in references.items():
            times[k].append(ref(calls))
        if r % 2 == 1:
            times["python"].append(cpu_us(python_call, calls))
    line = f"{name}: Python {np.median(times['python']):9.2f} us CPU"
    for k in references:
        ratios = np.array(times["python"]) / np.array(times[k])
        line += (f" | {k} {np.median(times[k]):9.2f} us, ratio median {np.median(ratios):.3f}"
                 f" (rounds {ratios.min():.3f}-{ratios.max():.3f})")
    print(line)


def main():
    config = ecodrive.load_config(None, ["mpc.threads=1"])
    u = np.full(E, 0.1)
    for certified, calls in ((False, 5000), (True, 100)):
        env = ecodrive.VecEnv(config, E, certified=certified)
        env.reset()
        refs = {"C++ VecEnv::Step": lambda n, env=env: env._step_cpu_us(u, n)}
        if not certified:
            refs["C++ VecWorld::Step"] = lambda n, env=env: env._world_step_cpu_us(u, n)
        paired(f"VecEnv.step E={E} {'certified' if certified else 'uncertified'}", lambda env=env: env.step(u),
               refs, calls)
    certifier = ecodrive.Certifier(config)
    i = np.arange(E)
    x = np.column_stack([-1.0 + 10.0 * i / (E - 1.0), -3.0 + 6.0 * np.fmod(0.618 * i, 1.0)])
    u_rl = 3.0 * np.sin(i)
    ap = np.zeros((E, certifier.horizon))
    use_rl, vc, has_vc = np.ones(E, bool), np.zeros(E), np.zeros(E, bool)
    unknown_vc = np.ma.masked_array(vc, mask=~has_vc)  # speeds unknown, as in the C++ reference call
    paired(f"Certifier.certify batch {E}", lambda: certifier.certify(x, u_rl, ap, v_c=unknown_vc),
           {"C++ Certifier::CertifyBatch": lambda n: certifier._core._certify_batch_cpu_us(
               x, u_rl, use_rl, ap, vc, has_vc, n)}, 100)


if __name__ == "__main__":
    main()
