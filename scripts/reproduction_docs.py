#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The generated parts of docs/reproduction.md (the tables of `ntoa-sim reproduce`) and of README.md (the
summary table of the main job), written from a reproduce output folder, or checked against it; and the
figures the prose of docs/reproduction.md quotes, checked against the same run (prose is edited by hand).

Usage: reproduction_docs.py --write OUT_DIR     rewrite both generated blocks
       reproduction_docs.py --check OUT_DIR     exit 1, naming the first difference, if either is stale
"""
import argparse
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC_MARKERS = ("<!-- BEGIN GENERATED: ntoa-sim reproduce -->", "<!-- END GENERATED -->")
README_MARKERS = ("<!-- BEGIN GENERATED: reproduce summary -->", "<!-- END GENERATED: reproduce summary -->")


def run(d, run_id):
    for r in d["runs"]:
        if r["id"] == run_id:
            return r
    raise KeyError(f"reproduce.json has no run '{run_id}'")


def interval(r):
    first = r["collision_intervals_s"][0]
    return f"[{first[0]:.2f}, {first[1]:.2f}] s ({r['min_distance_m']:.3f} m)"


def summary_table(d):
    """The README's claims table, every figure from reproduce.json."""
    ntoa = [r for r in d["runs"] if r["scheme"] == "ntoa"]
    keep = [r for r in d["runs"] if r["scheme"] in ("ntoa", "lee-buss") and r["noise"] == "zero"] + ntoa
    point_min = min(r["min_distance_m"] for r in keep if r["scenario"] == "point")
    window_min = min(r["min_distance_m"] for r in keep if r["scenario"] == "window")
    t2 = ", ".join(f"{100 * row['worst_relative_deviation']:.1f} %" for row in d["table2"])
    th4 = d["theorem4"]
    lb = run(d, "point_lee-buss_constant_continuous")
    t1 = {row["mode"]: row for row in d["table1"] if row["kp"] == 10.0}
    rounding = {row["scheme"]: row for row in d["rounding"]}
    drift = {s: rounding[s]["last_circle_m"] / rounding[s]["first_circle_m"] for s in ("mvn", "lee-buss")}
    rows = [
        ("MVN comes closer than 0.05 m", "point [4.91, 6.25] s, window [2.67, 3.96] s",
         f"point {interval(run(d, 'point_mvn_zero_continuous'))}, window {interval(run(d, 'window_mvn_zero_continuous'))}"),
        ("Lee & Buss and NTOA keep d_m > 0.05 m", "yes",
         f"{point_min:.3f} m (point), {window_min:.3f} m (window), every noise"),
        ("Table 2, constant noise, kP = kI = 1e3 / 1e4 / 1e5", "9.5e-5 .. 1.9e-6 m", f"within {t2} of the paper"),
        ("Theorem 4 bound, time-varying noise, kP = kI = 1e3", f"{th4['bound_m']:.1e} m",
         f"steady-state max {th4['observed_max_error_m']:.1e} m"),
        ("Lee & Buss fails under constant noise", '"the simulation failed"',
         f"outcome {lb['outcome']}: {lb.get('reason', '')}"),
        ("Table 1 (zero noise, kP = kI = 10)", f"{max(t1['discrete']['paper_mav_error_m']):.1e} m",
         f"{max(t1['discrete']['mav_error_m']):.1e} m at 1 kHz discrete; {max(t1['continuous']['mav_error_m']):.0e} m continuous (see the doc)"),
        ("rounding noise is tolerated (fixed point vs double, ten circles)", "claimed",
         f"NTOA's deviation stays at 1e-9 m (first circle {rounding['ntoa']['first_circle_m']:.2e}, last "
         f"{rounding['ntoa']['last_circle_m']:.2e}); Lee & Buss's drifts {drift['lee-buss']:.1f}x, MVN's {drift['mvn']:.1f}x"),
    ]
    lines = ["| claim | paper | ours |", "|---|---|---|"] + [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(lines) + "\n"


def short_e(x):
    """1 significant figure and a bare exponent, as the prose writes it: 7.4e-6."""
    mantissa, exponent = f"{x:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def quoted_figures(d):
    """The phrases the prose of docs/reproduction.md quotes from a run, each formatted from reproduce.json."""
    window_mvn, point_mvn = run(d, "window_mvn_zero_continuous"), run(d, "point_mvn_zero_continuous")
    keep = [r for r in d["runs"] if r["scenario"] == "point" and r["scheme"] in ("ntoa", "lee-buss")]
    t1 = {row["mode"]: row for row in d["table1"] if row["kp"] == 10.0}
    continuous = [e for row in d["table1"] if row["mode"] == "continuous" for e in row["mav_error_m"]]
    rounding = {row["scheme"]: row for row in d["rounding"]}
    drift = {s: rounding[s]["last_circle_m"] / rounding[s]["first_circle_m"] for s in ("mvn", "lee-buss")}
    w0, w1 = window_mvn["collision_intervals_s"][0]
    p0, p1 = point_mvn["collision_intervals_s"][0]
    return [
        f"MVN passes within {window_mvn['min_distance_m']:.3f} m during [{w0:.2f}, {w1:.2f}] s",
        f"MVN violates during [{p0:.2f}, {p1:.2f}] s (minimum {point_mvn['min_distance_m']:.3f} m)",
        f"Lee & Buss and NTOA keep {min(r['min_distance_m'] for r in keep):.3f} m under every noise",
        f"about 1e{math.floor(math.log10(min(continuous)))} to 1e{math.ceil(math.log10(max(continuous)))} m",
        f"({short_e(max(t1['discrete']['mav_error_m']))} m for kP = kI = 10 against the paper's "
        f"{short_e(max(t1['discrete']['paper_mav_error_m']))} m)",
        f"within {100 * max(row['worst_relative_deviation'] for row in d['table2']):.0f} % of the paper's for all three gains",
        f"Lee & Buss grows {drift['lee-buss']:.1f}x from the first circle to the last, MVN {drift['mvn']:.1f}x over the "
        f"{rounding['mvn']['end_s']:.0f} s it runs",
        f"leaves a joint range after {rounding['mvn']['end_s']:.0f} s",
    ]


def missing_quotes(text, d):
    """The quoted phrases the prose (outside the generated block) does not contain, line breaks aside."""
    prose = " ".join(text.split(DOC_MARKERS[0])[0].split())
    return [q for q in quoted_figures(d) if q not in prose]


def replace_block(text, markers, body, where):
    begin, end = markers
    if begin not in text or end not in text:
        raise SystemExit(f"reproduction_docs: {where} lacks the markers {begin} ... {end}")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + "\n\n" + body + "\n" + end + tail


def first_difference(a, b):
    for n, (x, y) in enumerate(zip(a.splitlines(), b.splitlines()), start=1):
        if x != y:
            return f"line {n}: has '{x.strip()}', a fresh run gives '{y.strip()}'"
    return "the lengths differ"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = p.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", metavar="OUT_DIR")
    mode.add_argument("--check", metavar="OUT_DIR")
    a = p.parse_args()
    out = a.write or a.check
    with open(os.path.join(out, "tables.md")) as f:
        tables = f.read()
    with open(os.path.join(out, "reproduce.json")) as f:
        results = json.load(f)
    targets = [("docs/reproduction.md", DOC_MARKERS, tables), ("README.md", README_MARKERS, summary_table(results))]
    stale = 0
    for rel, markers, body in targets:
        path = os.path.join(ROOT, rel)
        with open(path) as f:
            text = f.read()
        fresh = replace_block(text, markers, body, rel)
        if a.write:
            with open(path, "w") as f:
                f.write(fresh)
        elif fresh != text:
            print(f"reproduction_docs: {rel} is stale ({first_difference(text, fresh)}); run scripts/update_reproduction_doc.sh")
            stale += 1
        else:
            print(f"reproduction_docs: {rel} matches the run")
    with open(os.path.join(ROOT, "docs/reproduction.md")) as f:
        missing = missing_quotes(f.read(), results)
    for q in missing:
        print(f"reproduction_docs: docs/reproduction.md's prose does not say '{q}', which the run gives; edit the prose")
    if not missing:
        print("reproduction_docs: every figure the prose of docs/reproduction.md quotes matches the run")
    return 1 if stale or missing else 0


if __name__ == "__main__":
    sys.exit(main())
