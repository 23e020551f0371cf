#!/usr/bin/python3
"""The ring-road table of results/ring/README.md from the runs of scripts/ring_runs.sh.

    /usr/bin/python3 scripts/ring_table.py OUT [--seeds 1,2,3]

Reads OUT/s<seed>_*/ring.csv and prints, per run and seed, the wave measures and the change
of the velocity std, fleet energy and throughput against that seed's all-human ring
(OUT/s<seed>_all_human), then the issue-25 targets for every certified rmpc_rl run.
"""

import argparse
import csv
import glob
import os
import sys


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pct(x, ref):
    return 100.0 * (x - ref) / ref


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="the directory scripts/ring_runs.sh wrote")
    ap.add_argument("--seeds", default="1,2,3")
    args = ap.parse_args()
    seeds = [s for s in args.seeds.split(",") if s]
    table = {}  # (seed, name) -> row
    for seed in seeds:
        base = os.path.join(args.out, f"s{seed}_all_human", "ring.csv")
        if not os.path.exists(base):
            sys.exit(f"ring_table: {base} does not exist")
        for d in sorted(glob.glob(os.path.join(args.out, f"s{seed}_*"))):
            tag = os.path.basename(d)[len(f"s{seed}_"):]
            for r in rows_of(os.path.join(d, "ring.csv")):
                name = "all_human" if tag == "all_human" else (f"{r['run']} {tag[3:]}" if tag.startswith("fs_") else r["run"])
                table[(seed, name)] = r
    names = sorted({n for _, n in table}, key=lambda n: (n != "all_human", n))
    print("| controller | seed | velocity std m/s | vs all-human | fleet kJ/km | vs all-human | throughput veh/h | "
          "vs all-human | mean speed m/s | CAV kJ/km | braking events | min gap m | CAV min gap m | collisions |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in names:
        for seed in seeds:
            r = table.get((seed, n))
            if r is None:
                continue
            h = table[(seed, "all_human")]
            f = lambda k: float(r[k])
            hf = lambda k: float(h[k])
            print(f"| {n} | {seed} | {f('velocity_std_m_s'):.3f} | {pct(f('velocity_std_m_s'), hf('velocity_std_m_s')):+.1f} % | "
                  f"{f('fleet_kj_per_km'):.1f} | {pct(f('fleet_kj_per_km'), hf('fleet_kj_per_km')):+.1f} % | "
                  f"{f('throughput_veh_h'):.1f} | {pct(f('throughput_veh_h'), hf('throughput_veh_h')):+.2f} % | "
                  f"{f('mean_speed_m_s'):.3f} | {f('cav_kj_per_km'):.1f} | {r['braking_events']} | {f('min_gap_m'):.2f} | "
                  f"{f('cav_min_gap_m'):.2f} | {r['collisions']} |")
    # FollowerStopper's best (lowest fleet energy) over the U within 2 % of the all-human throughput.
    print()
    for seed in seeds:
        h = table[(seed, "all_human")]
        ok = [(float(r["fleet_kj_per_km"]), n) for (s, n), r in table.items()
              if s == seed and n.startswith("follower_stopper ")
              and abs(pct(float(r["throughput_veh_h"]), float(h["throughput_veh_h"]))) <= 2.0]
        best = min(ok) if ok else None
        print(f"seed {seed}: best FollowerStopper within 2 % throughput: "
              + (f"{best[1]} at {best[0]:.1f} kJ/km" if best else "none"))
        for n in names:
            if not n.startswith("rmpc_rl"):
                continue
            r = table.get((seed, n))
            if r is None:
                continue
            dstd = pct(float(r["velocity_std_m_s"]), float(h["velocity_std_m_s"]))
            de = pct(float(r["fleet_kj_per_km"]), float(h["fleet_kj_per_km"]))
            dq = pct(float(r["throughput_veh_h"]), float(h["throughput_veh_h"]))
            checks = [("std >= 80 % lower", dstd <= -80.0), ("energy >= 40 % lower", de <= -40.0),
                      ("throughput within 2 %", abs(dq) <= 2.0),
                      ("energy <= best FS", best is not None and float(r["fleet_kj_per_km"]) <= best[0]),
                      ("0 collisions", int(r["collisions"]) == 0)]
            print(f"  {n}: std {dstd:+.1f} %, energy {de:+.1f} %, throughput {dq:+.2f} %: "
                  + ", ".join(f"{c} {'met' if ok_ else 'NOT met'}" for c, ok_ in checks))


if __name__ == "__main__":
    main()
