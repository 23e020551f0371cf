#!/usr/bin/python3
"""The held-out NGSIM test-event table of issue 24 (kinetic-neutral steady state) from an
`ecodrive evaluate` per_event cases.csv.

    /usr/bin/python3 scripts/report_test_events.py CASES.csv [--base idm_c] [--d0 3] [--mean-of t1 t2 t3] > table.md

Per controller, the mean over its cases of each case's kJ/km after eval.transient_s, kinetic-neutral
(`*_steady_kinetic_neutral`: the window's energy minus K(v_end) - K(v at the steady start)):
holistic (CAV + HDV) and the CAV alone, the plain steady holistic beside, the holistic % below
--base, and the CAV's % below the recorded human follower (the vehicle the CAV replaces,
`recorded_follower_kj_per_km_steady_kinetic_neutral`, the same steps, the same K). Every mean is
over the cases where all the controllers' and the recorded follower's figures are finite (paired;
the count is printed). Also the mean time gap (s, steps with v_c >= 1 m/s), collisions (steps,
cases), constraint violations and certifier fallbacks summed over the cases. --mean-of adds a row
with the mean of those controllers' rows (e.g. the policies of training seeds 1-3).
"""
import argparse
import csv
import math
import sys
from collections import defaultdict

NEED = ("case", "controller", "d0_m", "holistic_kj_per_km_steady", "recorded_follower_kj_per_km_steady", "cav_kj_per_km_steady_kinetic_neutral",
        "holistic_kj_per_km_steady_kinetic_neutral", "recorded_follower_kj_per_km_steady_kinetic_neutral",
        "mean_time_gap_s", "collisions", "constraint_violations", "fallbacks")
ENERGY = ("holistic_kj_per_km_steady_kinetic_neutral", "cav_kj_per_km_steady_kinetic_neutral",
          "holistic_kj_per_km_steady", "recorded_follower_kj_per_km_steady")


def fail(msg):
    print(f"report_test_events: {msg}", file=sys.stderr)
    sys.exit(2)


def number(path, row, column):
    try:
        return float(row[column])
    except ValueError:
        fail(f"{path}: case {row['case']} controller {row['controller']}: column {column} is not a number ({row[column]!r})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases")
    ap.add_argument("--base", default="idm_c", help="the human in the CAV slot (default idm_c)")
    ap.add_argument("--d0", help="d0 (m) of the rows to use (needed when the file has several)")
    ap.add_argument("--mean-of", nargs="+", default=[], metavar="LABEL", help="controllers to average in one more row")
    a = ap.parse_args()
    try:
        with open(a.cases, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{a.cases}: {e.strerror}")
    if not rows:
        fail(f"{a.cases}: no rows")
    missing = [c for c in NEED if c not in rows[0]]
    if missing:
        fail(f"{a.cases}: missing columns {', '.join(missing)} (an ecodrive evaluate cases.csv of a per_event run, "
             "built with the recorded follower's kinetic-neutral column)")
    d0s = sorted({r["d0_m"] for r in rows})
    if a.d0 is None and len(d0s) > 1:
        fail(f"{a.cases}: several d0 ({', '.join(d0s)}); choose one with --d0")
    d0 = float(a.d0 if a.d0 is not None else d0s[0])
    rows = [r for r in rows if float(r["d0_m"]) == d0]
    if not rows:
        fail(f"{a.cases}: no rows at d0 = {d0:g} (has {', '.join(d0s)})")
    by = defaultdict(dict)  # controller -> case -> row
    for r in rows:
        by[r["controller"]][r["case"]] = r
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    if a.base not in by:
        fail(f"{a.cases}: no controller `{a.base}` (has {', '.join(controllers)})")
    unknown = [c for c in a.mean_of if c not in by]
    if unknown:
        fail(f"{a.cases}: --mean-of {', '.join(unknown)}: no such controller (has {', '.join(controllers)})")
    cases = set.intersection(*(set(c) for c in by.values()))
    paired = []
    for case in sorted(cases, key=int):
        values = [number(a.cases, by[c][case], k) for c in controllers for k in ENERGY]
        values.append(number(a.cases, by[a.base][case], "recorded_follower_kj_per_km_steady_kinetic_neutral"))
        if all(math.isfinite(v) for v in values):
            paired.append(case)
    if not paired:
        fail(f"{a.cases}: no case with finite kinetic-neutral figures for every controller and the recorded follower")
    mean = lambda c, k: sum(number(a.cases, by[c][i], k) for i in paired) / len(paired)
    human = mean(a.base, "recorded_follower_kj_per_km_steady_kinetic_neutral")
    human_plain = mean(a.base, "recorded_follower_kj_per_km_steady")
    base = mean(a.base, "holistic_kj_per_km_steady_kinetic_neutral")
    w = sys.stdout.write
    w(f"d0 = {d0:g} m; {len(paired)} paired cases of {len(cases)}; recorded human follower (CAV slot), "
      f"steady kinetic-neutral: {human:.2f} kJ/km (steady, not kinetic-neutral: {human_plain:.2f})\n\n")
    w(f"| controller | holistic kJ/km, steady kinetic-neutral | below {a.base} | CAV kJ/km, steady kinetic-neutral | "
      f"CAV below the recorded human | holistic kJ/km, steady (not kinetic-neutral) | mean time gap s | "
      f"collisions (cases) | violations | fallbacks |\n")
    w("|" + "---|" * 10 + "\n")
    def row(c):
        tg = [number(a.cases, by[c][i], "mean_time_gap_s") for i in paired]
        tg = [t for t in tg if math.isfinite(t)]
        coll = [int(number(a.cases, by[c][i], "collisions")) for i in paired]
        return {"hol": mean(c, "holistic_kj_per_km_steady_kinetic_neutral"),
                "cav": mean(c, "cav_kj_per_km_steady_kinetic_neutral"),
                "steady": mean(c, "holistic_kj_per_km_steady"),
                "tg": sum(tg) / len(tg) if tg else float("nan"),
                "coll": sum(coll), "coll_cases": sum(1 for x in coll if x > 0),
                "viol": sum(int(number(a.cases, by[c][i], "constraint_violations")) for i in paired),
                "fb": sum(int(number(a.cases, by[c][i], "fallbacks")) for i in paired)}

    rows = [(c, row(c)) for c in controllers]
    if a.mean_of:
        group = [row(c) for c in a.mean_of]
        m = {k: sum(g[k] for g in group) / len(group) for k in ("hol", "cav", "steady", "tg")}
        m.update({k: sum(g[k] for g in group) for k in ("coll", "coll_cases", "viol", "fb")})
        rows.append((f"mean of {', '.join(a.mean_of)}", m))
    for c, r in rows:
        below = "–" if c == a.base else f"{100 * (1 - r['hol'] / base):+.2f} %"
        w(f"| {c} | {r['hol']:.2f} | {below} | {r['cav']:.2f} | {100 * (1 - r['cav'] / human):+.2f} % | "
          f"{r['steady']:.2f} | {r['tg']:.2f} | {r['coll']} ({r['coll_cases']}) | {r['viol']} | {r['fb']} |\n")


if __name__ == "__main__":
    main()
