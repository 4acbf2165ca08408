#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Draws one run in the spirit of the paper's figures: (a) the arm and the end-effector path against the
desired circle with the obstacle, (b) d_m(t) against the safety distance, (c) e(t) per axis."""
import argparse
import csv
import json

import matplotlib
import numpy

matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def draw_sphere(ax, centre, radius):
    """A wireframe sphere: the surface a sphere's or a capsule's end keeps the links from."""
    u, v = numpy.mgrid[0:2 * numpy.pi:16j, 0:numpy.pi:9j]
    ax.plot_wireframe(centre[0] + radius * numpy.cos(u) * numpy.sin(v), centre[1] + radius * numpy.sin(u) * numpy.sin(v),
                      centre[2] + radius * numpy.cos(v), color="m", lw=0.5, alpha=0.6)


def draw_obstacle(ax, ob):
    """A point as a dot, a segment or a window's edges as lines; with a radius (sphere, capsule) the surface too."""
    radius = ob.get("radius_m", 0.0)
    for a_pt, b_pt in ob["edges"]:
        if a_pt == b_pt and radius == 0.0:
            ax.scatter([a_pt[0]], [a_pt[1]], [a_pt[2]], color="m", s=40, label="obstacle")
        elif a_pt != b_pt:
            ax.plot([a_pt[0], b_pt[0]], [a_pt[1], b_pt[1]], [a_pt[2], b_pt[2]], color="m", lw=2.5)
        if radius > 0.0:
            draw_sphere(ax, a_pt, radius)
            if a_pt != b_pt:
                draw_sphere(ax, b_pt, radius)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--csv", required=True)
    p.add_argument("--meta", required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    with open(a.meta) as f:
        meta = json.load(f)
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"plot_run.py: {a.csv} has no samples")
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    t = col("t_s")
    links = range(1, 1 + sum(1 for k in rows[0] if k.startswith("link") and k.endswith("a_x_m")))

    fig = plt.figure(figsize=(15, 4.8))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    ax.plot(col("xd_m"), col("yd_m"), col("zd_m"), "k--", lw=1, label="desired path")
    ax.plot(col("x_m"), col("y_m"), col("z_m"), "r", lw=1.5, label="end effector")
    step = max(1, len(rows) // 12)
    for i in range(0, len(rows), step):
        r = rows[i]
        for l in links:
            xs = [float(r[f"link{l}{e}_x_m"]) for e in "ab"]
            ys = [float(r[f"link{l}{e}_y_m"]) for e in "ab"]
            zs = [float(r[f"link{l}{e}_z_m"]) for e in "ab"]
            ax.plot(xs, ys, zs, color="tab:blue", lw=0.8, alpha=0.5)
    for ob in meta.get("obstacles", []):
        draw_obstacle(ax, ob)
    # Equal scale on the three axes, so the arm and the obstacle keep their shapes.
    xs_all, ys_all, zs_all = col("x_m") + col("xd_m"), col("y_m") + col("yd_m"), col("z_m") + col("zd_m")
    for l in links:
        for e in "ab":
            xs_all += col(f"link{l}{e}_x_m")
            ys_all += col(f"link{l}{e}_y_m")
            zs_all += col(f"link{l}{e}_z_m")
    half = 0.5 * max(max(v) - min(v) for v in (xs_all, ys_all, zs_all)) + 0.02
    for setter, v in ((ax.set_xlim, xs_all), (ax.set_ylim, ys_all), (ax.set_zlim, zs_all)):
        mid = 0.5 * (max(v) + min(v))
        setter(mid - half, mid + half)
    ax.set_box_aspect((1, 1, 1))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.set_zlabel("Z (m)")
    ax.set_title("(a) motion (arm in blue, obstacle magenta)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")

    ax = fig.add_subplot(1, 3, 2)
    ax.plot(t, col("d_m"), "b", label="$d_m$")
    ax.axhline(meta.get("safety_distance_m", 0.05), color="r", ls="--", label="safety distance")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("minimum link-obstacle distance (m)")
    d_min = meta["min_distance_m"]
    ax.set_title("(b) $d_m$, " + ("no obstacle" if d_min is None else f"min {d_min:.4f} m"), fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)

    ax = fig.add_subplot(1, 3, 3)
    for k, name in (("e_x_m", "$e_X$"), ("e_y_m", "$e_Y$"), ("e_z_m", "$e_Z$")):
        ax.plot(t, col(k), label=name)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("Cartesian error (m)")
    ax.set_title("(c) e(t), MAV [" + ", ".join(f"{v:.2e}" for v in meta["mav_error_m"]) + "] m", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    if "eo_x_rad" in rows[0]:  # a pose task: its orientation error on a second axis
        ax2 = ax.twinx()
        for k, name in (("eo_x_rad", "$e_{o,X}$"), ("eo_y_rad", "$e_{o,Y}$"), ("eo_z_rad", "$e_{o,Z}$")):
            ax2.plot(t, col(k), ls="--", lw=0.9, label=name)
        ax2.set_ylabel("orientation error (rad)")
        ax2.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        ax2.legend(fontsize=8, loc="lower right")

    title = meta.get("title") or (f"{meta['scenario']} {meta['scheme']} avoidance={meta.get('avoidance', 'escape')} "
                                  f"noise={meta['noise']} {meta['mode']}")
    if meta.get("outcome", "ok") != "ok":
        title += f"  [{meta['outcome']}: {meta.get('reason', '')}]"
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
