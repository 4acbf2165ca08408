#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The rounding-noise figure: |e_fixed(t) - e_double(t)| of MVN, Lee & Buss and NTOA over ten circles."""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--csv", required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for key, label in (("mvn_m", "MVN"), ("lee_buss_m", "Lee & Buss"), ("ntoa_m", "NTOA kP = kI = 10")):
        pts = [(float(r["t_s"]), float(r[key])) for r in rows if r[key]]
        ax.semilogy([t for t, _ in pts], [max(v, 1e-13) for _, v in pts], label=label, lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|e_fixed - e_double| (m)")
    ax.set_title("Q31.32 rounding: ten circles at 1 kHz, point scene (MVN stops where a joint leaves its range)")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
