#!/usr/bin/python3
"""Energy against traffic efficiency (issue 24 item 5): the figures of results/traffic/figures/.

    /usr/bin/python3 scripts/report_energy_throughput.py --sumo results/traffic/sumo \
        --bound-sumo results/bound_sumo --cycles results/traffic/cycles/cases.csv --out results/traffic/figures

Writes into --out (made if missing):
- sumo_cav_energy_vs_throughput.png, sumo_cav_energy_vs_speed.png: one panel per SUMO variant (main
  flow x CAV share) of --sumo (scripts/traffic_sumo_matrix.sh's OUT): the CAVs' kJ/km (mean over
  completed trips) against every vehicle's throughput / mean speed, one filled marker per controller
  (mean over the cosim seeds), small dots for the single seeds. With --bound-sumo the CAV-only bound
  is drawn at the idm run's throughput / speed, at idm's kJ/km x (bound / idm over the bound's
  solved segments): the level idm would reach with the bound's relative saving (the bound is solved
  behind the leaders of a separate idm run, results/bound_sumo/README.md).
- cycles_holistic_vs_time_gap.png (with --cycles, an `ecodrive evaluate` cases.csv): one panel per
  leader family (leader name without a trailing _<n>, so platoons_1..4 are one family): mean
  holistic kJ/km against the mean of the cases' mean_time_gap_s, per controller, and a dashed line at
  --cycles-base's mean time gap + 0.2 s (the issue's limit); a log time axis where the gaps span > 10x.
- points.csv: every plotted value (figure, panel, controller, x, y), to check the figures against.
With --report FILE (e.g. results/report.md, which scripts/make_report.py writes) the section between
the markers below is replaced (or appended) with the figures made, linked relative to FILE, and the
command; the rest of FILE is kept. Only the inputs given are drawn. Exit 2 with a message naming the
input on bad input; every file is written atomically.
"""
import argparse
import csv
import math
import os
import re
import sys
from collections import defaultdict

import report_sumo_inputs as inputs

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

BASELINE_MARKERS = {"idm": ("s", "black"), "idm_c": ("s", "black"), "rmpc": ("D", "tab:gray")}
POLICY_MARKERS = ["o", "^", "v", "P", "X", "*", "h", "<", ">"]
POLICY_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink",
                  "tab:olive", "tab:cyan"]


def fail(msg):
    print(f"report_energy_throughput: {msg}", file=sys.stderr)
    sys.exit(2)


class Styles:
    """One marker and colour per controller label, the same in every figure."""

    def __init__(self):
        self.known = {}

    def __call__(self, label):
        if label in BASELINE_MARKERS:
            return BASELINE_MARKERS[label]
        if label not in self.known:
            i = len(self.known)
            self.known[label] = (POLICY_MARKERS[i % len(POLICY_MARKERS)], POLICY_COLOURS[i % len(POLICY_COLOURS)])
        return self.known[label]


def save(fig, path):
    fig.savefig(path + ".tmp", dpi=120, format="png")
    os.replace(path + ".tmp", path)


def grid(n):
    cols = min(3, n)
    return (n + cols - 1) // cols, cols


def sumo_figures(matrix, bound, base, out, styles, points):
    variants = sorted(matrix)
    for measure, xlabel, name in (("throughput", "throughput, every vehicle (veh/h)", "sumo_cav_energy_vs_throughput.png"),
                                  ("speed", "mean speed, every vehicle (m/s)", "sumo_cav_energy_vs_speed.png")):
        rows, cols = grid(len(variants))
        fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.8 * rows), squeeze=False)
        for ax in axes.flat[len(variants):]:
            ax.set_visible(False)
        for ax, variant in zip(axes.flat, variants):
            v = matrix[variant]
            panel = f"q{variant[0]} p{variant[1]:g}"
            for label in v["labels"]:
                marker, colour = styles(label)
                xs = [v["per_seed"][s][label][measure] for s in v["seeds"]]
                ys = [v["per_seed"][s][label]["cav"] for s in v["seeds"]]
                ax.scatter(xs, ys, s=12, marker=marker, color=colour, alpha=0.35, linewidths=0)
                x, y = v["mean"][label][measure], v["mean"][label]["cav"]
                ax.scatter([x], [y], s=60, marker=marker, color=colour, edgecolors="black", linewidths=0.5,
                           label=label, zorder=3)
                points.append((name, panel, label, x, y))
            if bound is not None and variant in bound and base in v["labels"]:
                b = bound[variant]
                x = v["mean"][base][measure]
                y = v["mean"][base]["cav"] * b["bound"] / b["recorded"]
                ax.scatter([x], [y], s=110, marker="*", color="gold", edgecolors="black", linewidths=0.6, zorder=4,
                           label="bound: idm x (bound / idm on its solved segments)")
                points.append((name, panel, "bound (idm x bound/idm on segments)", x, y))
                title_bound = f"; bound {100 * b['saving']:.1f} % below idm"
            else:
                title_bound = ""
            ax.set_title(f"main flow {variant[0]} veh/h, CAV share {variant[1]:g}{title_bound}", fontsize=9)
            ax.set_xlabel(xlabel)
            ax.set_ylabel("CAV kJ/km")
            ax.grid(alpha=0.3)
        handles, labels = axes.flat[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
        fig.suptitle("SUMO highway: CAV energy against traffic efficiency "
                     f"(large markers: mean over cosim seeds {', '.join(map(str, matrix[variants[0]]['seeds']))}; "
                     "dots: single seeds)", fontsize=10)
        fig.tight_layout(rect=(0, 0.05, 1, 1))
        save(fig, os.path.join(out, name))
        plt.close(fig)


def read_cycles(path):
    if not os.path.isfile(path):
        fail(f"{path}: no such file (an ecodrive evaluate cases.csv)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"leader", "controller", "d0_m", "holistic_kj_per_km", "mean_time_gap_s"}
    if not rows or not need <= set(rows[0]):
        fail(f"{path}: expected a cases.csv with columns {', '.join(sorted(need))}")
    return rows


def cycles_figure(rows, path, d0, cycles_base, out, styles, points):
    d0s = sorted({r["d0_m"] for r in rows})
    if d0 is None:
        if len(d0s) > 1:
            fail(f"{path}: several d0 ({', '.join(d0s)}); choose one with --d0")
        d0 = d0s[0]
    rows = [r for r in rows if float(r["d0_m"]) == float(d0)]
    if not rows:
        fail(f"{path}: no rows at d0 = {d0} (has {', '.join(d0s)})")
    cells = defaultdict(lambda: defaultdict(list))  # family -> controller -> rows
    order = []
    for r in rows:
        family = re.sub(r"_\d+$", "", r["leader"])
        cells[family][r["controller"]].append(r)
        if r["controller"] not in order:
            order.append(r["controller"])
    families = list(dict.fromkeys(re.sub(r"_\d+$", "", r["leader"]) for r in rows))
    name = "cycles_holistic_vs_time_gap.png"
    nrows, ncols = grid(len(families))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.8 * nrows), squeeze=False)
    for ax in axes.flat[len(families):]:
        ax.set_visible(False)
    for ax, family in zip(axes.flat, families):
        for label in order:
            cases = cells[family].get(label)
            if not cases:
                continue
            try:
                tg = [float(r["mean_time_gap_s"]) for r in cases]
                e = [float(r["holistic_kj_per_km"]) for r in cases]
            except ValueError as err:
                fail(f"{path}: {family}/{label}: not a number ({err})")
            tg = [t for t in tg if math.isfinite(t)]
            if not tg or not all(math.isfinite(x) for x in e):
                fail(f"{path}: {family}/{label}: no finite mean_time_gap_s or a non-finite holistic_kj_per_km")
            x, y = sum(tg) / len(tg), sum(e) / len(e)
            marker, colour = styles(label)
            ax.scatter([x], [y], s=60, marker=marker, color=colour, edgecolors="black", linewidths=0.5,
                       label=f"{label} ({len(cases)})", zorder=3)
            points.append((name, family, label, x, y))
        base = cells[family].get(cycles_base)
        if base:
            limit = sum(float(r["mean_time_gap_s"]) for r in base) / len(base) + 0.2
            ax.axvline(limit, color="black", lw=0.8, ls="--", label=f"{cycles_base} + 0.2 s")
        xs = [p[3] for p in points if p[0] == name and p[1] == family]
        log = max(xs) / min(xs) > 10.0 if min(xs) > 0 else False
        if log:  # a policy that drops back hundreds of seconds would squash the others
            ax.set_xscale("log")
            ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(f"{family} (d0 = {float(d0):g} m)", fontsize=10)
        ax.set_xlabel("mean time gap (s" + (", log)" if log else ")"))
        ax.set_ylabel("holistic kJ/km (CAV + HDV)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="best", title="controller (cases)", title_fontsize=7)
    fig.suptitle("Behind the leader families: holistic energy against the mean time gap (whole episode, "
                 "means over the cases)", fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(out, name))
    plt.close(fig)


SECTION_BEGIN = "<!-- begin: scripts/report_energy_throughput.py -->"
SECTION_END = "<!-- end: scripts/report_energy_throughput.py -->"
CAPTIONS = {
    "sumo_cav_energy_vs_throughput.png": "SUMO highway, per variant: CAV kJ/km against every vehicle's throughput "
                                         "(mean over cosim seeds; the bound at idm's throughput)",
    "sumo_cav_energy_vs_speed.png": "SUMO highway, per variant: CAV kJ/km against every vehicle's mean speed",
    "cycles_holistic_vs_time_gap.png": "Behind each leader family: holistic kJ/km against the mean time gap "
                                       "(dashed: the human baseline's + 0.2 s)",
}


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def update_report(report, figures, out, command):
    if not os.path.isfile(report):
        fail(f"--report {report}: no such file")
    text = open(report).read()
    begin, end = text.find(SECTION_BEGIN), text.find(SECTION_END)
    if (begin < 0) != (end < 0) or (begin >= 0 and end < begin):
        fail(f"--report {report}: one of the markers {SECTION_BEGIN!r} / {SECTION_END!r} without the other")
    lines = [SECTION_BEGIN, "## Energy against traffic efficiency (issue 24)", "",
             "Made by `" + command + "` (this section only; `scripts/make_report.py` does not write it).", ""]
    for name in figures:
        rel = os.path.relpath(os.path.join(out, name), os.path.dirname(os.path.abspath(report)))
        lines += [f"### {CAPTIONS[name]}", f"![{name}]({rel})", ""]
    lines.append(SECTION_END)
    section = "\n".join(lines)
    if begin >= 0:
        text = text[:begin] + section + text[end + len(SECTION_END):]
    else:
        text = text.rstrip("\n") + "\n\n" + section + "\n"
    write_atomically(report, text)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sumo", help="SUMO matrix directory (q<flow>_p<share>_s<seed>/traffic.csv, cases.csv)")
    ap.add_argument("--bound-sumo", help="SUMO bound directory (q.._p.._s../{idm,bound}/cases.csv); needs --sumo")
    ap.add_argument("--cycles", help="an ecodrive evaluate cases.csv behind leader families")
    ap.add_argument("--d0", help="d0 (m) of the --cycles rows to draw (needed when the file has several)")
    ap.add_argument("--base", default="idm", help="the SUMO human baseline's label (default idm), where the bound is drawn")
    ap.add_argument("--cycles-base", default="idm_c",
                    help="the --cycles human baseline (default idm_c): a dashed line at its mean time gap + 0.2 s")
    ap.add_argument("--out", required=True, help="directory for the PNGs and points.csv")
    ap.add_argument("--report", help="a markdown file whose figure section to replace or append (e.g. results/report.md)")
    a = ap.parse_args()
    if not a.sumo and not a.cycles:
        fail("nothing to draw: give --sumo and/or --cycles")
    if a.bound_sumo and not a.sumo:
        fail("--bound-sumo needs --sumo (the bound is drawn beside the matrix's idm)")
    styles, points = Styles(), []
    try:
        matrix = inputs.load_matrix(a.sumo) if a.sumo else None
        bound = inputs.load_bound(a.bound_sumo) if a.bound_sumo else None
        if bound is not None:
            inputs.require_label(matrix, a.base)
    except inputs.ReportInputError as e:
        fail(str(e))
    cycles = read_cycles(a.cycles) if a.cycles else None
    os.makedirs(a.out, exist_ok=True)
    if matrix is not None:
        sumo_figures(matrix, bound, a.base, a.out, styles, points)
    if cycles is not None:
        cycles_figure(cycles, a.cycles, a.d0, a.cycles_base, a.out, styles, points)
    tmp = os.path.join(a.out, "points.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["figure", "panel", "controller", "x", "y"])
        for p in points:
            w.writerow([p[0], p[1], p[2], f"{p[3]:.6g}", f"{p[4]:.6g}"])
    os.replace(tmp, os.path.join(a.out, "points.csv"))
    figures = list(dict.fromkeys(p[0] for p in points))
    if a.report:
        update_report(a.report, figures, a.out, "/usr/bin/python3 scripts/report_energy_throughput.py " +
                      " ".join(sys.argv[1:]))
    print(f"wrote {', '.join(figures)} and points.csv ({len(points)} points) into {a.out}")


if __name__ == "__main__":
    main()
