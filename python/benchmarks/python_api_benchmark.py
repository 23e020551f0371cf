#!/usr/bin/env python3
"""Speed of the Python API against its C++ counterparts (benchmarks/vec_env_benchmark.cc,
same configs, actions and states): VecEnv.step at E = 64 certified / uncertified, and
Certifier.certify on a batch of 64 independent rows. Default config, mpc.threads = 1.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/python_api_benchmark.py
    build/bin/vec_env_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

Reports the median over repetitions of the mean wall and CPU time per call (us); compare the
CPU times with Google Benchmark's CPU column on a loaded machine (wall time there counts
other processes' turns).
"""

import time

import numpy as np

import ecodrive

E = 64


def per_call_us(fn, calls, repetitions=7):
    """(wall, CPU) median over repetitions of the mean time per call, us."""
    fn()  # warm
    wall, cpu = [], []
    for _ in range(repetitions):
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(calls):
            fn()
        wall.append((time.perf_counter() - t0) / calls * 1e6)
        cpu.append((time.process_time() - c0) / calls * 1e6)
    return f"wall {np.median(wall):8.2f} us   CPU {np.median(cpu):8.2f} us"


def main():
    config = ecodrive.load_config(None, ["mpc.threads=1"])
    u = np.full(E, 0.1)
    for certified, calls in ((False, 20000), (True, 300)):
        env = ecodrive.VecEnv(config, E, certified=certified)
        env.reset()
        print(f"VecEnv.step E={E} {'certified' if certified else 'uncertified'}: "
              f"{per_call_us(lambda: env.step(u), calls)}")
    certifier = ecodrive.Certifier(config)
    i = np.arange(E)
    x = np.column_stack([-1.0 + 10.0 * i / (E - 1.0), -3.0 + 6.0 * np.fmod(0.618 * i, 1.0)])
    u_rl = 3.0 * np.sin(i)
    ap = np.zeros((E, certifier.horizon))
    print(f"Certifier.certify batch {E}: {per_call_us(lambda: certifier.certify(x, u_rl, ap), 300)}")
    print(f"Certifier core batch {E} (no input checks): "
          f"{per_call_us(lambda: certifier._core.certify(x, u_rl, np.ones(E, bool), ap), 300)}")


if __name__ == "__main__":
    main()
