#!/usr/bin/python3
"""Gap and speed traces around cut-ins from `ecodrive cosim` output directories.

    /usr/bin/python3 scripts/plot_cosim.py results/cosim_p10 [more dirs ...] --out FIG.png \
        [--max-events 6]

Reads DIR/cut_in_traces.csv (written by `ecodrive cosim`) and DIR/events.csv. For each run
(controller) it draws the first --max-events cut-ins: the bumper-to-bumper gap to the leader
and the CAV/leader speeds against the time since the cut-in, with the steps on the brake
backup marked. Needs matplotlib only (the system python, /usr/bin/python3).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_files import read_csv, save_figure  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+", help="ecodrive cosim output directories")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--max-events", type=int, default=6, help="cut-ins drawn per run")
    args = ap.parse_args()

    traces = {}  # (dir, run) -> {event: rows}
    for d in args.dirs:
        path = os.path.join(d, "cut_in_traces.csv")
        if not os.path.exists(path):
            sys.exit(f"plot_cosim: {path} does not exist (not an ecodrive cosim directory?)")
        for r in read_csv(path):
            traces.setdefault((os.path.basename(os.path.normpath(d)), r["run"]), {}).setdefault(int(r["event"]), []).append(r)
    if not traces:
        sys.exit("plot_cosim: no cut-ins in the given directories")

    keys = sorted(traces)
    fig, axes = plt.subplots(2, len(keys), figsize=(4.2 * len(keys), 6.5), squeeze=False, sharex=True)
    for col, key in enumerate(keys):
        ax_gap, ax_v = axes[0][col], axes[1][col]
        events = sorted(traces[key])[: args.max_events]
        for i, ev in enumerate(events):
            rows = traces[key][ev]
            t = [float(r["t_rel_s"]) for r in rows]
            real = [r["leader"] != "" for r in rows]
            gap = [float(r["gap_m"]) if ok else float("nan") for r, ok in zip(rows, real)]
            color = plt.cm.tab10(i % 10)
            ax_gap.plot(t, gap, color=color, lw=1.2, label=f"{rows[0]['cav']} (event {ev})")
            backup = [(tt, g) for tt, g, r in zip(t, gap, rows) if r["status"] == "backup_brake"]
            if backup:
                ax_gap.plot(*zip(*backup), "x", color=color, ms=4)
            hit = [(tt, g) for tt, g, r in zip(t, gap, rows) if r["collision"] == "1"]
            if hit:
                ax_gap.plot(*zip(*hit), "o", color="red", ms=6, mfc="none")
            ax_v.plot(t, [float(r["v_c_m_s"]) for r in rows], color=color, lw=1.2)
            ax_v.plot(t, [float(r["v_p_m_s"]) if ok else float("nan") for r, ok in zip(rows, real)], color=color,
                      lw=0.8, ls="--")
        ax_gap.axvline(0.0, color="k", lw=0.6)
        ax_v.axvline(0.0, color="k", lw=0.6)
        ax_gap.axhline(0.0, color="r", lw=0.6)
        ax_gap.set_title(f"{key[0]}: {key[1]}")
        ax_gap.set_ylabel("gap to leader s_pc [m]")
        ax_v.set_ylabel("speed [m/s] (CAV solid, leader dashed)")
        ax_v.set_xlabel("time since cut-in [s]")
        ax_gap.legend(fontsize=6, loc="upper right")
    fig.suptitle("Cut-ins in SUMO traffic (x: brake backup, o: collision)")
    fig.tight_layout()
    save_figure(fig, args.out, "plot_cosim")


if __name__ == "__main__":
    main()
