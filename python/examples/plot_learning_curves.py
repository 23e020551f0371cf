#!/usr/bin/env python3
"""Learning curves of the Python TD3 example next to the C++ trainer's, as one PNG:
return and holistic kJ/km per episode (moving average over --window episodes).

    /usr/bin/python3 python/examples/plot_learning_curves.py \
        --python runs/python_td3/learning_curve.csv --cpp runs/cpp_td3/metrics.csv --out curves.png
"""

import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    """(episode, return, holistic kJ/km) sorted by episode, from either file (same column names)."""
    with open(path, newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["episode"]))
    return (np.array([int(r["episode"]) for r in rows]), np.array([float(r["return"]) for r in rows]),
            np.array([float(r["holistic_kj_per_km"]) for r in rows]))


def moving_average(x, window):
    window = max(1, min(window, len(x)))
    return np.convolve(x, np.ones(window) / window, mode="valid")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--python", required=True, help="learning_curve.csv of td3_certified.py")
    p.add_argument("--cpp", required=True, help="metrics.csv of an `ecodrive train` run directory")
    p.add_argument("--window", type=int, default=20)
    p.add_argument("--out", required=True, help="PNG to write")
    args = p.parse_args()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for label, path in (("Python TD3 (VecEnv certified)", args.python), ("C++ trainer (rmpc_rl)", args.cpp)):
        episode, ret, kj = read(path)
        for ax, y in zip(axes, (ret, kj)):
            ax.plot(episode[len(episode) - len(moving_average(y, args.window)):], moving_average(y, args.window),
                    label=label)
    axes[0].set_ylabel("episode return")
    axes[1].set_ylabel("holistic kJ/km")
    for ax in axes:
        ax.set_xlabel("episode")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"certified TD3, moving average over {args.window} episodes")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
