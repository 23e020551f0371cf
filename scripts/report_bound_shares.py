#!/usr/bin/python3
"""Per SUMO variant, the share of the CAV-only bound's saving over idm that each controller captures.

    /usr/bin/python3 scripts/report_bound_shares.py SUMO_MATRIX BOUND_SUMO [--base idm] > table.md

SUMO_MATRIX: scripts/traffic_sumo_matrix.sh's OUT (q<flow>_p<share>_s<seed>/{traffic,cases}.csv,
e.g. results/traffic/sumo); BOUND_SUMO: results/bound_sumo (q.._p.._s../{idm,bound}/cases.csv).

What is compared (the controllers' CAVs meet other leaders than the idm CAVs the bound was solved
behind, so no controller can be measured on the bound's segments):
- bound saving b = 1 - bound / idm, the two CAV kJ/km over the segments the bound solved, mean over
  the variant's seeds of each seed's totals (scripts/bound_sumo_table.py's `bound saving`);
- a controller's saving c = 1 - E_c / E_idm, E = its CAVs' kJ/km in the matrix run (mean over
  completed trips, mean over the seeds: scripts/traffic_sumo_table.py's CAV column), against the
  matrix's own idm run of the same variant and seeds;
- share = c / b. `rmpc_rl (mean)` averages the certified RL policies first (the issue's mean over
  policies x seeds). Throughput and mean speed (every vehicle) are beside, as % against idm.
"""
import argparse
import sys

import report_sumo_inputs as inputs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sumo_matrix")
    ap.add_argument("bound_sumo")
    ap.add_argument("--base", default="idm", help="the human-driven CAV slot's label in the matrix (default idm)")
    a = ap.parse_args()
    try:
        matrix = inputs.load_matrix(a.sumo_matrix)
        bound = inputs.load_bound(a.bound_sumo)
        inputs.require_label(matrix, a.base)
    except inputs.ReportInputError as e:
        print(f"report_bound_shares: {e}", file=sys.stderr)
        sys.exit(2)
    w = sys.stdout.write
    w("| main flow veh/h | CAV share | seeds (matrix / bound) | bound saving (solved segments) | controller | "
      "CAV kJ/km | saving vs idm | share of the bound's saving | throughput vs idm | mean speed vs idm |\n")
    w("|" + "---|" * 10 + "\n")
    missing = []
    for variant in sorted(matrix):
        v = matrix[variant]
        if variant not in bound:
            missing.append(variant)
            continue
        b = bound[variant]
        base = v["mean"][a.base]
        rows = [(l, v["mean"][l]) for l in v["labels"] if l != a.base]
        rl = [l for l in v["labels"] if v["factory"][l] == "rmpc_rl"]
        if len(rl) > 1:
            rows.append(("rmpc_rl (mean)", {k: sum(v["mean"][l][k] for l in rl) / len(rl) for k in inputs.MEASURES}))
        seeds = f"{','.join(map(str, v['seeds']))} / {','.join(map(str, b['seeds']))}"
        w(f"| {variant[0]} | {variant[1]:g} | {seeds} | {100 * b['saving']:.1f} % | {a.base} | {base['cav']:.1f} | – | – | – | – |\n")
        for label, m in rows:
            c = 1.0 - m["cav"] / base["cav"]
            share = c / b["saving"] if b["saving"] > 0 else float("nan")
            share_text = f"{share:.2f}" if b["saving"] > 0 else "n/a (bound not below idm)"
            w(f"| {variant[0]} | {variant[1]:g} | {seeds} | {100 * b['saving']:.1f} % | {label} | {m['cav']:.1f} | "
              f"{100 * c:+.2f} % | {share_text} | {100 * (m['throughput'] / base['throughput'] - 1):+.2f} % | "
              f"{100 * (m['speed'] / base['speed'] - 1):+.2f} % |\n")
    if missing:
        w("\nNo bound for: " + ", ".join(f"q{q} p{p:g}" for q, p in missing) + "\n")


if __name__ == "__main__":
    main()
