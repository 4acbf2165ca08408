#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Runs ntoa-bench and writes the measured ratios into docs/performance.md (between the markers).

Usage: bench/report.py [--bench build/host/bench/ntoa-bench] [--doc docs/performance.md] [--repetitions 5]
Medians over the repetitions are compared; only ratios of benchmarks from the same run are reported.
"""
import argparse
import json
import platform
import subprocess
import sys
from pathlib import Path

BEGIN = "<!-- BEGIN GENERATED: bench/report.py -->"
END = "<!-- END GENERATED -->"

# (ours, peer, target ratio or None, what it shows)
RATIOS = [
    ("svd/ntoa/3x7/double", "svd/eigen_jacobi/3x7/double", 3.0, "3x7 SVD vs Eigen JacobiSVD (full U, V)"),
    ("svd/ntoa/6x7/double", "svd/eigen_jacobi/6x7/double", None, "6x7 SVD vs Eigen JacobiSVD (full U, V)"),
    ("pinv/ntoa/3x7/double", "pinv/eigen_jacobi/3x7/double", None, "3x7 J^+ (SVD + pseudoinverse) vs Eigen"),
    ("step/ntoa/window/double", "peer/kdl_fk_jac_pinv", 10.0, "full NTOA step, window obstacle, vs KDL FK+Jac+pinv"),
    ("step/ntoa/point/double", "peer/kdl_fk_jac_pinv", None, "full NTOA step, point obstacle, vs KDL FK+Jac+pinv"),
    ("step/ntoa/window/float", "peer/kdl_fk_jac_pinv", None, "full NTOA step in float, window, vs KDL (double)"),
    ("step/ntoa/panda_pose/double", "peer/kdl_panda_fk_jac_pinv_6d", None,
     "full NTOA pose-task step (m = 6), Panda, point, vs KDL FK+Jac+pinv for the 6-D twist"),
    ("step/ntoa/panda_pose/float", "peer/kdl_panda_fk_jac_pinv_6d", None, "the same in float, vs KDL (double)"),
    ("step/ntoa/panda_pose/fixed", "peer/kdl_panda_fk_jac_pinv_6d", None, "the same in Q31.32, vs KDL (double)"),
]


def run(bench, repetitions):
    cmd = [bench, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
           "--benchmark_report_aggregates_only=true"]
    print("running:", " ".join(cmd), file=sys.stderr)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    medians = {}
    counters = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median":
            medians[b["run_name"]] = b["real_time"] if b["time_unit"] == "ns" else None
            extra = {k: v for k, v in b.items() if k in ("worst_sweeps", "penrose_jxj")}
            if extra:
                counters[b["run_name"]] = extra
    return data["context"], medians, counters


def render(context, medians, counters, repetitions):
    lines = [BEGIN, "",
             f"Measured on {platform.machine()} with {context.get('num_cpus', '?')} CPUs at "
             f"{context.get('mhz_per_cpu', '?')} MHz, median of {repetitions} repetitions, one run, "
             f"library build type {context.get('library_build_type', '?')}.", "",
             "| benchmark | median ns | counters |", "|---|---:|---|"]
    for name, ns in medians.items():
        extra = ", ".join(f"{k} = {v:.3g}" for k, v in counters.get(name, {}).items())
        lines.append(f"| `{name}` | {ns:.0f} | {extra} |")
    lines += ["", "| comparison | ratio (peer / ours) | target | met |", "|---|---:|---:|---|"]
    for ours, peer, target, what in RATIOS:
        if ours not in medians or peer not in medians:
            continue
        ratio = medians[peer] / medians[ours]
        met = "" if target is None else ("yes" if ratio >= target else "**no**")
        lines.append(f"| {what} | {ratio:.2f} | {'' if target is None else f'>= {target:g}'} | {met} |")
    lines += ["", END]
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bench", default="build/host/bench/ntoa-bench")
    p.add_argument("--doc", default="docs/performance.md")
    p.add_argument("--repetitions", type=int, default=5)
    a = p.parse_args()
    if not Path(a.bench).exists():
        sys.exit(f"report.py: benchmark binary {a.bench} not found; build with cmake --build --preset host")
    context, medians, counters = run(a.bench, a.repetitions)
    block = render(context, medians, counters, a.repetitions)
    doc = Path(a.doc)
    text = doc.read_text() if doc.exists() else f"# Performance\n\n{BEGIN}\n{END}\n"
    if BEGIN not in text or END not in text:
        sys.exit(f"report.py: {a.doc} lacks the generated-section markers")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    doc.write_text(head + block + tail)
    print(block)


if __name__ == "__main__":
    main()
