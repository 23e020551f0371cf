#!/usr/bin/python3
"""Per leader family tables (issue 10 targets) from `ecodrive evaluate` directories.
    /usr/bin/python3 scripts/family_table.py results/eval_pool_s1/test_events results/eval_pool_s1/leaders
Families: every per_event evaluation is one family ("NGSIM events"); in a leaders evaluation
each drive cycle is its own family and the NGSIM platoon leaders (platoons_*) are one. Per
family and controller: mean holistic kJ/km over its cases, whole episode and steady state
(after eval.transient_s, the *_steady columns), the percentage below rmpc, idm_c and rl,
mean |u_s - u_L| with its p95 and share of steps above 0.1 m/s^2 (means over the cases),
collisions and constraint violations; per_event also the CAV's own
consumption against the recorded follower. Prints markdown."""
import csv
import math
import os
import sys


def read(path):
    with open(os.path.join(path, "cases.csv"), newline="") as f:
        return list(csv.DictReader(f))


def num(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return math.nan


def family(r, per_event):
    if per_event:
        return "NGSIM events"
    leader = r["leader"]
    return "NGSIM platoons" if leader.startswith("platoons") else leader


def mean(xs):
    xs = [x for x in xs if math.isfinite(x)]
    return sum(xs) / len(xs) if xs else math.nan


def pct(base, other):
    return 100.0 * (base - other) / base if math.isfinite(base) and math.isfinite(other) else math.nan


def f(x, d=2):
    return "–" if not math.isfinite(x) else ("%.*f" % (d, x))


def main(dirs):
    out = ["| family | controller | cases | mean | steady | below rmpc % (whole / steady) | below idm_c % | "
           "vs rl % | mean abs(u_s - u_L) | p95 | share > 0.1 | collisions | violations |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    follower = ["| family | controller | cases | own kJ/km (whole / steady) | recorded follower | below it % (whole / steady) |",
                "|---|---|---|---|---|---|"]
    for d in dirs:
        rows = read(d)
        per_event = all(r["leader"].startswith("event_") for r in rows)
        fams = []
        for r in rows:
            if family(r, per_event) not in fams:
                fams.append(family(r, per_event))
        ctrls = []
        for r in rows:
            if r["controller"] not in ctrls:
                ctrls.append(r["controller"])
        for fam in fams:
            stats = {}
            for c in ctrls:
                rs = [r for r in rows if r["controller"] == c and family(r, per_event) == fam]
                stats[c] = dict(n=len(rs), whole=mean([num(r, "holistic_kj_per_km") for r in rs]),
                                steady=mean([num(r, "holistic_kj_per_km_steady") for r in rs]),
                                corr=mean([num(r, "mean_abs_rl_correction") for r in rs]),
                                p95=mean([num(r, "p95_abs_rl_correction") for r in rs]),
                                frac=mean([num(r, "frac_rl_correction_above_0.1") for r in rs]),
                                coll=sum(int(num(r, "collisions")) for r in rs),
                                viol=sum(int(num(r, "constraint_violations")) for r in rs), rows=rs)
            for c in ctrls:
                s = stats[c]
                if c == "idm":  # scenario A: no CAV, not comparable holistically
                    continue
                def below(b):
                    if b not in stats or b == c:
                        return "–"
                    return "%s / %s" % (f(pct(stats[b]["whole"], s["whole"])), f(pct(stats[b]["steady"], s["steady"])))
                out.append("| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %d | %d |" % (
                    fam, c, s["n"], f(s["whole"]), f(s["steady"]), below("rmpc"), below("idm_c"), below("rl"),
                    f(s["corr"], 3), f(s["p95"], 3), f(100.0 * s["frac"], 1) + (" %" if math.isfinite(s["frac"]) else ""),
                    s["coll"], s["viol"]))
                if per_event:
                    rs = [r for r in s["rows"] if math.isfinite(num(r, "recorded_follower_kj_per_km"))]
                    if rs:
                        own = "cav_kj_per_km"
                        ow, rw = mean([num(r, own) for r in rs]), mean([num(r, "recorded_follower_kj_per_km") for r in rs])
                        pair = [(num(r, own + "_steady"), num(r, "recorded_follower_kj_per_km_steady")) for r in rs]
                        pair = [p for p in pair if math.isfinite(p[0]) and math.isfinite(p[1])]
                        os_, rs_ = mean([p[0] for p in pair]), mean([p[1] for p in pair])
                        follower.append("| %s | %s | %d | %s / %s | %s / %s | %s / %s |" % (
                            fam, c, len(rs), f(ow), f(os_), f(rw), f(rs_), f(pct(rw, ow)), f(pct(rs_, os_))))
    print("\n".join(out))
    if len(follower) > 2:
        print("\nAgainst the recorded human follower (the vehicle in the follower/CAV slot only):\n")
        print("\n".join(follower))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
