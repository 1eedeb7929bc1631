#!/usr/bin/env python3
"""Flicker of box against Gaussian reflectance-field bases under a small moving light: the image's
total over the light's azimuth, each relative to the direct render's mean total (left), and each
frame's relative L2 error (right), from the CSV
reflectance_field_test writes with PENUMBRA_FIGURE_DIR (tools/demo/reflectance_figures.sh).

Usage: plot_reflectance_aliasing.py CSV PNG   (matplotlib, e.g. Debian's python3-matplotlib)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    az = [float(r["azimuth_rad"]) for r in rows]
    mean = sum(float(r["direct_total"]) for r in rows) / len(rows)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.4), dpi=96)
    for key, label, style in (("direct_total", "direct render", "k-"),
                              ("box_total", "box bases (4x4-texel patches)", "C0o-"),
                              ("gaussian_total", "Gaussian bases (overlap 0.6)", "C1s-")):
        ax.plot(az, [float(r[key]) / mean for r in rows], style, ms=3, lw=1, label=label)
    ax.set_xlabel("light azimuth [rad]")
    ax.set_ylabel("image total / direct mean")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.legend(fontsize=7)
    for key, label, style in (("box_rel_l2", "box", "C0o-"), ("gaussian_rel_l2", "Gaussian", "C1s-")):
        bx.plot(az, [float(r[key]) for r in rows], style, ms=3, lw=1, label=label)
    bx.set_xlabel("light azimuth [rad]")
    bx.set_ylabel("relative L2 against the direct render")
    bx.grid(True, lw=0.3, alpha=0.5)
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
