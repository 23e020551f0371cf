"""Shared by the plot scripts: reading a CSV as dicts and writing a figure atomically."""

import csv
import os


def read_csv(path):
    """The rows of `path` as dicts keyed by the header."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save_figure(fig, out, tool, dpi=110):
    """Writes `fig` to `out` through a temporary file (a reader never sees half a PNG)."""
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, out)
    print(f"{tool}: {out}")
