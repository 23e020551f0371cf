#!/usr/bin/python3
"""Time-space diagrams of the ring road from `ecodrive cosim` output directories (scenario ring).

    /usr/bin/python3 scripts/plot_ring.py results/ring/s1_all_human results/ring/s1 [more dirs ...] \
        --out FIG.png [--runs follower_stopper,rmpc_rl] [--from 200]

Reads DIR/ring_trajectories.csv (one row per vehicle and period: position along the ring,
speed, whether the controller drives it) and DIR/ring.csv (the switch-on time). One panel per
(directory, run): every vehicle's position against time, coloured by speed, the driven CAVs
in black, the switch-on as a vertical line; a lap wraps from L back to 0. Needs matplotlib
only (the system python, /usr/bin/python3).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_files import read_csv, save_figure  # noqa: E402


def rows_of(path):
    if not os.path.exists(path):
        sys.exit(f"plot_ring: {path} does not exist (not an ecodrive cosim ring directory?)")
    return read_csv(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+", help="ecodrive cosim output directories of scenario ring")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--runs", default="", help="comma-separated run labels to draw (default: all)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.0, help="first time drawn, s")
    args = ap.parse_args()
    wanted = set(filter(None, args.runs.split(",")))

    panels = []  # (title, rows, switch_on, length)
    for d in args.dirs:
        ring = {r["run"]: r for r in rows_of(os.path.join(d, "ring.csv"))}
        by_run = {}
        for r in rows_of(os.path.join(d, "ring_trajectories.csv")):
            if float(r["t_s"]) >= args.t_from:
                by_run.setdefault(r["run"], []).append(r)
        for run, rows in by_run.items():
            if wanted and run not in wanted and ring[run]["controller"] != "none (all human)":
                continue
            m = ring[run]
            title = (f"{os.path.basename(os.path.normpath(d))}: {m['controller']}\n"
                     f"std {float(m['velocity_std_m_s']):.2f} m/s, fleet {float(m['fleet_kj_per_km']):.0f} kJ/km")
            panels.append((title, rows, float(m["switch_on_s"]) if int(m["cavs"]) > 0 else None, float(m["length_m"])))
    if not panels:
        sys.exit("plot_ring: no runs to draw")

    cols = min(3, len(panels))
    nrows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5.0 * cols, 3.8 * nrows), squeeze=False, constrained_layout=True)
    vmax = max(float(r["speed_m_s"]) for _, rows, _, _ in panels for r in rows)
    for i, (title, rows, switch_on, length) in enumerate(panels):
        ax = axes[i // cols][i % cols]
        human = [r for r in rows if r["controlled"] == "0"]
        sc = ax.scatter([float(r["t_s"]) for r in human], [float(r["position_m"]) for r in human], s=0.3,
                        c=[float(r["speed_m_s"]) for r in human], cmap="viridis", vmin=0.0, vmax=vmax, rasterized=True)
        driven = [r for r in rows if r["controlled"] == "1"]
        if driven:
            ax.scatter([float(r["t_s"]) for r in driven], [float(r["position_m"]) for r in driven], s=0.6, c="k",
                       rasterized=True, label="CAV (controller)")
            ax.legend(fontsize=6, loc="upper right", markerscale=6)
        if switch_on is not None:
            ax.axvline(switch_on, color="r", lw=0.8)
        ax.set_ylim(0.0, length)
        ax.set_title(title, fontsize=8)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("position on the ring [m]")
    for j in range(len(panels), nrows * cols):
        axes[j // cols][j % cols].axis("off")
    fig.colorbar(sc, ax=axes, shrink=0.6, label="speed [m/s]")
    fig.suptitle("Ring road: time-space diagrams (red line: the CAV switches on)")
    save_figure(fig, args.out, "plot_ring")


if __name__ == "__main__":
    main()
