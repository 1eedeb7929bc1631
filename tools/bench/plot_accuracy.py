#!/usr/bin/env python3
"""Plots of penumbra-bench accuracy: for every <knob>.csv in DIR, <knob>.png with two log-log
panels (vertex error against bake seconds and against frame milliseconds), one curve per
(knob, map, mesh), and the Pareto front of all the points of the panel marked.

Usage: plot_accuracy.py DIR   (matplotlib, e.g. Debian's python3-matplotlib)
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FLOOR = 1e-7  # errors of exactly 0 (the reference setting itself) sit here on the log axis


def pareto(points):
    """Points not beaten on both time and error, sorted by time."""
    front, best = [], float("inf")
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


def plot(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    curves = {}
    for r in rows:
        key = r["knob"] if len({x["map"] for x in rows}) == 1 and len({x["mesh"] for x in rows}) == 1 \
            else f'{r["knob"]} / {r["map"]} / {r["mesh"]}'
        curves.setdefault(key, []).append(r)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), dpi=72)
    for ax, col, label in ((axes[0], "bake_s", "bake time [s]"), (axes[1], "frame_ms", "frame time [ms]")):
        allpts = []
        for key, rs in curves.items():
            t = [max(float(r[col]), 1e-6) for r in rs]
            e = [max(float(r["error_vertex_rel_l2"]), FLOOR) for r in rs]
            ax.plot(t, e, marker="o", ms=3, lw=1, label=key)
            for ti, ei, r in zip(t, e, rs):
                ax.annotate(r["value"], (ti, ei), fontsize=6, xytext=(2, 2), textcoords="offset points")
            allpts += list(zip(t, e))
        front = pareto(allpts)
        ax.plot([p[0] for p in front], [p[1] for p in front], ls="none", marker="o", ms=8,
                mfc="none", mec="black", mew=1.2, label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("relative L2 error (vertex)")
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
    axes[1].legend(fontsize=6, loc="best")
    name = os.path.splitext(os.path.basename(path))[0]
    fig.suptitle(f"{name}: error against time ({rows[0]['reference']})", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.splitext(path)[0] + ".png")
    plt.close(fig)


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.stderr.write("usage: plot_accuracy.py DIR (a penumbra-bench accuracy output directory)\n")
        return 1
    files = sorted(glob.glob(os.path.join(sys.argv[1], "*.csv")))
    if not files:
        sys.stderr.write(f"plot_accuracy.py: no CSV files in {sys.argv[1]}\n")
        return 2
    for p in files:
        plot(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
