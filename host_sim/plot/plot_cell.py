#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The cell experiments' figure: per cell scene, the closest distance between the arm and the
moving obstacle over time for NTOA in the damper mode (told the obstacle's velocity over the bus), MVN and
NTOA with the paper's escape; the line is the damper's safe distance d_s."""
import argparse
import csv
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--csv", required=True)
    p.add_argument("--safety", type=float, required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    scenes = OrderedDict()
    with open(a.csv) as f:
        for r in csv.DictReader(f):
            scenes.setdefault(r["scene"], []).append(r)
    if not scenes:
        raise SystemExit("plot_cell.py: no rows in " + a.csv)
    fig, axes = plt.subplots(1, len(scenes), figsize=(5 * len(scenes), 4.2), squeeze=False)
    series = (("damper_m", "NTOA, damper", "tab:green"), ("mvn_m", "MVN", "tab:red"), ("escape_m", "NTOA, paper's escape", "tab:blue"))
    for ax, (scene, rows) in zip(axes[0], scenes.items()):
        t = [float(r["t_s"]) for r in rows]
        for key, label, colour in series:
            ax.plot(t, [float(r[key]) for r in rows], label=label, color=colour, lw=1.2)
        ax.axhline(a.safety, color="k", lw=0.8, ls="--", label="d_s")
        ax.set_ylim(bottom=min(0.0, min(float(r[k]) for r in rows for k, _, _ in series)))
        ax.set_title(scene)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("closest distance d (m)")
        ax.grid(True, alpha=0.3)
    axes[0][0].legend(loc="upper right", fontsize=8)
    fig.suptitle("moving obstacles over the bus (100 Hz updates), 1 kHz loop")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
