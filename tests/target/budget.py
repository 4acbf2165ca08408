#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Measures one Cortex-M target against the issue's budgets and writes them as JSON.

flash = .text + .ARM.exidx + .data, static RAM = .data + .bss (the reserved stack excluded), both for the
controller-alone image and the self-test image (arm-none-eabi-size -A); worst-case stack of one control
step (ControlLoop::finish_cycle, or the run_cycle it calls where it was inlined) from GCC's -fcallgraph-info=su call graph with -fstack-usage sizes,
in the controller image and in the self-test image (whose loop compiles the damper mode too);
instructions per control step from the self-test under QEMU -icount shift=0, where SysTick (25 MHz)
advances one tick per 40 instructions. Exit status 1 if a budget is missed, 2 if a measurement failed.
"""
import argparse
import glob
import json
import re
import shlex
import subprocess
import sys

CLOCK_MHZ = {"cortex-m3": 72, "cortex-m4f": 168, "cortex-m7": 400}
INSTRUCTIONS_PER_TICK = 40
BUDGET = {"flash_bytes": 32 * 1024, "ram_bytes": 4 * 1024, "stack_bytes": 2 * 1024}
WINDOW_INSTRUCTIONS = {"cortex-m3": 60000, "cortex-m4f": 20000}
# Branches written in assembly, which GCC's call graph cannot see (caller symbol -> callee symbol, in the
# same translation unit): the Thumb-2 Q31.32 product's tail call to its general case (fixed_point.hpp).
ASSEMBLY_TAIL_CALLS = {"_ZN4ntoa12fixed_detail6thumb27mul_q32Exx": "ntoa_q32_mul_general"}


def sections(elf):
    out = subprocess.run(["arm-none-eabi-size", "-A", elf], check=True, capture_output=True, text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    flash = sizes.get(".text", 0) + sizes.get(".ARM.exidx", 0) + sizes.get(".data", 0)
    ram = sizes.get(".data", 0) + sizes.get(".bss", 0)
    return {"flash_bytes": flash, "ram_bytes": ram, "stack_reserved_bytes": sizes.get(".stack", 0)}


def call_graph(ci_files):
    """Nodes: title -> (label, own stack bytes); edges: title -> [titles]."""
    nodes, edges = {}, {}
    node_re = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"')
    edge_re = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
    for path in ci_files:
        text = open(path, errors="replace").read()
        for title, label in node_re.findall(text):
            m = re.search(r"(\d+) bytes \((static|dynamic|bounded)", label)
            own = int(m.group(1)) if m else 0
            if title not in nodes or own > nodes[title][1]:
                nodes[title] = (label.split("\\n")[0], own, m.group(2) if m else "unknown")
        for a, b in edge_re.findall(text):
            edges.setdefault(a, set()).add(b)
    for title in list(nodes):
        unit, _, symbol = title.rpartition(":")
        if symbol in ASSEMBLY_TAIL_CALLS:
            callee = f"{unit}:{ASSEMBLY_TAIL_CALLS[symbol]}"
            if callee not in nodes:
                raise RuntimeError(f"{callee}, the assembly tail call of {symbol}, is not in the call graph")
            edges.setdefault(title, set()).add(callee)
    return nodes, edges


def worst_stack(nodes, edges, root):
    memo, notes = {}, set()

    def visit(n, depth):
        if n in memo:
            return memo[n]
        if depth > 200:
            notes.add("recursion or a very deep graph: cut at depth 200")
            return 0
        label, own, kind = nodes.get(n, (n, 0, "unknown"))
        if kind == "dynamic":
            notes.add(f"dynamic stack in {label}")
        if "__indirect_call" in n:
            notes.add("indirect calls (the HAL's virtual CanPort/Clock) counted with the largest port method")
        best, deepest[n] = 0, None
        for c in edges.get(n, ()):
            d = visit(c, depth + 1)
            if d > best:
                best, deepest[n] = d, c
        memo[n] = own + best
        return memo[n]

    deepest = {}
    total = visit(root, 0)
    path, n = [], root
    while n is not None and len(path) < 200:
        label, own, _ = nodes.get(n, (n, 0, "unknown"))
        path.append(f"{own} {label.split('(')[0][-80:]}")
        n = deepest.get(n)
    return total, sorted(notes), path


def stack_of_step(build, image="ntoa-controller-limits", root="finish_cycle|run_cycle"):
    # Default: the image with the joint-limit term, whose step calls everything the paper's scheme does,
    # and more; from the control loop's cycle (finish_cycle, or the run_cycle it calls where it was inlined).
    files = glob.glob(f"{build}/**/{image}.elf.dir/**/*.ci", recursive=True)
    if not files:
        raise RuntimeError("no .ci call-graph files (built with -fcallgraph-info=su?)")
    nodes, edges = call_graph(files)
    # Indirect calls go to the port's methods: give them the largest frame among send/receive/now_us.
    port = max((own for t, (label, own, _) in nodes.items() if re.search(r"(send|receive|now_us|bus_state)", label) and ("Port" in label or "Clock" in label)), default=0)
    for t in list(nodes):
        if "__indirect_call" in t:
            nodes[t] = ("indirect call", port, "static")
    roots = [t for t, (label, _, _) in nodes.items() if re.search(root, label)]
    if not roots:
        raise RuntimeError(f"{root} not found in the call graph of {image}")
    results = [worst_stack(nodes, edges, r) for r in roots]
    worst = max(results, key=lambda r: r[0])
    return worst[0], sorted({n for r in results for n in r[1]}), worst[2]


def instructions(qemu, selftest, expected=("point", "window", "window_damper")):
    cmd = shlex.split(qemu) + ["-kernel", selftest]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    out = done.stdout + done.stderr  # semihosting writes may land on either
    scenes = {}
    for line in out.splitlines():
        m = re.match(r"(\w+): steps (\d+), min_distance_um (\d+), mav_error_nm (\d+), sweeps_max (\d+), "
                     r"ticks_per_step_max (\d+), ticks_per_step_mean (\d+), (PASS|FAIL)", line)
        if m:
            scenes[m.group(1)] = {"steps": int(m.group(2)), "min_distance_m": int(m.group(3)) * 1e-6,
                                  "mav_error_m": int(m.group(4)) * 1e-9, "sweeps_max": int(m.group(5)),
                                  "instructions_per_step_max": int(m.group(6)) * INSTRUCTIONS_PER_TICK,
                                  "instructions_per_step_mean": int(m.group(7)) * INSTRUCTIONS_PER_TICK,
                                  "pass": m.group(8) == "PASS"}
    if any(name not in scenes for name in expected):
        raise RuntimeError(f"{selftest} printed no results for {', '.join(expected)}:\n" + out)
    return scenes


def pose_step(qemu, build, elf):
    """The Panda pose task's step (pose_step.cpp): its image, its step's stack and its instructions."""
    stack, _, stack_path = stack_of_step(build, "ntoa-pose-step", r"pose_step\(")
    out = subprocess.run(shlex.split(qemu) + ["-kernel", elf], capture_output=True, text=True, timeout=900)
    m = re.search(r"orientation_error_nrad (\d+)", out.stdout + out.stderr)
    if not m:
        raise RuntimeError(f"{elf} printed no orientation error")
    return {"image": sections(elf), "step_stack_bytes": stack, "stack_path": stack_path,
            "scene": instructions(qemu, elf, ("panda_pose",))["panda_pose"], "mav_orientation_error_rad": int(m.group(1)) * 1e-9}


def main():
    ap = argparse.ArgumentParser()
    for a in ("--cpu", "--build", "--selftest", "--controller", "--controller-with-joint-limits", "--pose-step", "--qemu", "--out"):
        ap.add_argument(a, required=True)
    args = ap.parse_args()
    try:
        stack, notes, stack_path = stack_of_step(args.build)
        # The self-test's loop compiles both avoidance modes: its worst path is the deeper of the two.
        both_modes_stack, _, both_modes_path = stack_of_step(args.build, image="ntoa-selftest")
        report = {"cpu": args.cpu, "clock_mhz_assumed": CLOCK_MHZ[args.cpu],
                  "controller": sections(args.controller), "selftest": sections(args.selftest),
                  "controller_with_joint_limits": sections(args.controller_with_joint_limits),
                  "step_stack_bytes": stack, "stack_path": stack_path, "stack_notes": notes,
                  "both_modes_step_stack_bytes": both_modes_stack, "both_modes_stack_path": both_modes_path,
                  "scenes": instructions(args.qemu, args.selftest),
                  "panda_pose": pose_step(args.qemu, args.build, args.pose_step)}
    except (RuntimeError, subprocess.SubprocessError, OSError) as e:
        print(f"budget: measurement failed: {e}")
        return 2
    for s in list(report["scenes"].values()) + [report["panda_pose"]["scene"]]:
        s["time_per_step_us_at_clock"] = s["instructions_per_step_mean"] / report["clock_mhz_assumed"]
    checks = {
        "controller flash <= 32 KiB": report["controller"]["flash_bytes"] <= BUDGET["flash_bytes"],
        "controller static RAM <= 4 KiB": report["controller"]["ram_bytes"] <= BUDGET["ram_bytes"],
        "step stack <= 2 KiB": stack <= BUDGET["stack_bytes"],
        "step stack with the damper mode <= 2 KiB": both_modes_stack <= BUDGET["stack_bytes"],
    }
    if args.cpu in WINDOW_INSTRUCTIONS:
        limit = WINDOW_INSTRUCTIONS[args.cpu]
        checks[f"window step <= {limit} instructions"] = report["scenes"]["window"]["instructions_per_step_max"] <= limit
    # The damper mode's window step at most twice the escape's (means and maxima).
    escape, damper = report["scenes"]["window"], report["scenes"]["window_damper"]
    report["damper_to_escape"] = {k: damper[k] / escape[k] for k in ("instructions_per_step_mean", "instructions_per_step_max")}
    checks["damper window step <= 2x the escape's"] = max(report["damper_to_escape"].values()) <= 2.0
    report["checks"] = checks
    with open(args.out, "w") as f:
        json.dump(report, f, indent=2)
    print(json.dumps(report, indent=2))
    missed = [k for k, ok in checks.items() if not ok]
    if missed:
        print("budget missed: " + "; ".join(missed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
