#!/usr/bin/env python3
"""Per-family table of the clairvoyant bound beside evaluate's controllers (issue 24 item 2).

    scripts/bound_table.py BOUND_DIR/cases.csv EVAL_DIR/cases.csv [--controllers idm_c,rmpc]

Matches rows by (case_name, d0); a family is the leader name without its _N index (the NGSIM
platoon leaders platoons_1..4 are one family). Per family: mean holistic kJ/km, CAV and HDV
kJ/km and mean time gap (s) of the bound and of each controller, and the share of the
achievable saving over idm_c that each controller captures: (idm_c - c) / (idm_c - bound).
"""
import argparse
import csv
import collections
import re
import sys


def family(leader):
    return re.sub(r"_\d+$", "", leader)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bound")
    ap.add_argument("evaluate")
    ap.add_argument("--controllers", default="idm_c,rmpc")
    ap.add_argument("--baseline", default="idm_c")
    a = ap.parse_args()
    controllers = a.controllers.split(",")
    bound = {(r["case_name"], float(r["d0_m"])): r for r in csv.DictReader(open(a.bound))}
    rows = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in csv.DictReader(open(a.evaluate)):
        key = (r["case_name"], float(r["d0_m"]))
        if key not in bound or r["controller"] not in controllers:
            continue
        rows[(family(r["leader"]), key[1])][r["controller"]].append(r)
    for (fam, d0), by in rows.items():
        names = {r["case_name"] for r in by[controllers[0]]}
        by["bound"] = [bound[(n, d0)] for n in sorted(names)]
    cols = ["holistic_kj_per_km", "cav_kj_per_km", "hdv_kj_per_km", "mean_time_gap_s"]
    mean = lambda rs, c: sum(float(r[c]) for r in rs) / len(rs)
    out = sys.stdout
    out.write("| family | d0 m | cases | " + " | ".join(
        f"{n} holistic (CAV + HDV) kJ/km, TG s" for n in ["bound"] + controllers) +
        f" | achievable saving over {a.baseline} | " + " | ".join(f"{c} share" for c in controllers if c != a.baseline) + " |\n")
    out.write("|" + "---|" * (4 + len(controllers) + len([c for c in controllers if c != a.baseline])) + "\n")
    for (fam, d0), by in sorted(rows.items()):
        m = {n: {c: mean(rs, c) for c in cols} for n, rs in by.items()}
        cells = [f"{m[n]['holistic_kj_per_km']:.1f} ({m[n]['cav_kj_per_km']:.1f} + {m[n]['hdv_kj_per_km']:.1f}), "
                 f"{m[n]['mean_time_gap_s']:.2f}" for n in ["bound"] + controllers]
        base = m[a.baseline]["holistic_kj_per_km"]
        saving = base - m["bound"]["holistic_kj_per_km"]
        shares = [f"{(base - m[c]['holistic_kj_per_km']) / saving:.2f}" if saving > 0 else "n/a (bound above)"
                  for c in controllers if c != a.baseline]
        out.write(f"| {fam} | {d0:g} | {len(by['bound'])} | " + " | ".join(cells) +
                  f" | {saving:.1f} ({100 * saving / base:.1f} %) | " + " | ".join(shares) + " |\n")


if __name__ == "__main__":
    main()
