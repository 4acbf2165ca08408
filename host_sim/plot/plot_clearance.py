#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The clearance family figure: per random placement, the closest approach of NTOA with the
paper's escape against NTOA with the velocity damper, and the tracking error each costs."""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--csv", required=True)
    p.add_argument("--safety", type=float, required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    markers = {"point": "o", "segment": "s", "window": "^"}
    colours = {"zero": "tab:blue", "constant": "tab:orange", "time-varying": "tab:green"}
    for r in rows:
        kw = dict(marker=markers[r["shape"]], color=colours[r["noise"]], s=14, alpha=0.7)
        ax1.scatter(float(r["escape_d_m"]), float(r["damper_d_m"]), **kw)
        ax2.scatter(float(r["escape_mav_m"]), float(r["damper_mav_m"]), **kw)
    ax1.axhline(a.safety, color="k", lw=0.8)
    ax1.axvline(a.safety, color="k", lw=0.8, ls="--")
    ax1.set_xlabel("escape (the paper's): min d_m (m)")
    ax1.set_ylabel("damper: min d_m (m)")
    ax1.set_title("closest approach per placement and noise (lines: d_s)")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    lo = min(min(float(r["escape_mav_m"]), float(r["damper_mav_m"])) for r in rows)
    hi = max(max(float(r["escape_mav_m"]), float(r["damper_mav_m"])) for r in rows)
    ax2.plot([lo, hi], [lo, hi], color="k", lw=0.8)
    ax2.set_xlabel("escape: max MAV e (m)")
    ax2.set_ylabel("damper: max MAV e (m)")
    ax2.set_title("tracking cost (diagonal: equal)")
    for name, m in markers.items():
        ax1.scatter([], [], marker=m, color="grey", label=name)
    for name, c in colours.items():
        ax1.scatter([], [], marker="o", color=c, label=name + " noise")
    ax1.legend(fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
