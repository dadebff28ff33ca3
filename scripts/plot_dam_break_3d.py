#!/usr/bin/env python3
"""Plots and measures the 3D dam break on a box (SPHERIC Test 2, docs/validation/dam_break_3d.md)
against MARIN's experiment (Kleefsman et al. 2005).

  python3 scripts/plot_dam_break_3d.py RUN_DIR [RUN_DIR ...] [--out plots] [--until 2]

RUN_DIR holds one run of cases/dam_break_3d_obstacle.toml (its HDF5 file and monitor CSV); each
run is labelled by its folder name. Written to --out (default: the first RUN_DIR):

  heights.png    the water height at the four gauges H1–H4 against the experiment
  pressures.png  P1–P4 (the box face towards the water) and P5–P8 (its top)
  sections.png   the particles of the first run in the plane y = 0.47 through the box
                 (the sensors' plane), coloured by speed, at six times
  plan.png       the same runs seen from above, coloured by height
  measures.md    the goals' measures (below) as a markdown table, also printed

Measures, over 0 ≤ t ≤ --until (2 s, the goals' window), the same as tests/dam_break_3d.rs:
  arrival   first time h > 0.02 m at H1–H3 (H4 stands in the reservoir)
  mean |Δh| mean over the experiment's samples of |h − h_exp|, the run's height interpolated
            linearly; h is the monitor's height (where the particles' kernel-weighted volume
            on the gauge's vertical line is ½, docs/cases.md), 0 where the line is dry
  impact    first time p > 1000 Pa (0.19 ρgH) at P1–P4; peak = the largest value
  walls     the deepest any fluid particle of an output sits inside the box or beyond the tank
  mass      relative change of the monitor's total mass over the run
"""
import argparse
import csv
import math
import tomllib
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DATA = Path(__file__).resolve().parent.parent / "docs" / "validation" / "data"
EXPERIMENT = DATA / "kleefsman_2005_spheric2_exp.csv"
# The gauges in the monitor's order (the case file's `height` list) and their experiment columns.
GAUGES = [("H1", 0.496, "h_x0.496"), ("H2", 0.992, "h_x0.992"), ("H3", 1.488, "h_x1.488"),
          ("H4", 2.638, "h_x2.638")]
SENSORS = [f"P{k}" for k in range(1, 9)]
WET = 0.02  # m: a gauge is wet above this
IMPACT = 1000.0  # Pa: a sensor is hit above this
# The tank's inside (open top) and the box, for the check that no particle got through a wall.
TANK = (np.array([0.0, 0.0, 0.0]), np.array([3.22, 1.0, np.inf]))
BOX = (np.array([0.6635, 0.295, 0.0]), np.array([0.8245, 0.698, 0.161]))
SECTION_Y = 0.471
TIMES = [0.2, 0.4, 0.6, 1.0, 1.5, 2.0]


def read_csv(path):
    """Columns of a CSV whose header row follows `#` comment lines, as float arrays."""
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    names = rows[0].strip().split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in rows[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


class Run:
    def __init__(self, folder):
        self.folder = Path(folder)
        self.label = self.folder.name
        self.h5 = next(self.folder.glob("*.h5"))
        with h5py.File(self.h5, "r") as f:
            case = tomllib.loads(f.attrs["case_toml"])
        self.dx = case["resolution"]["dx"]
        self.flux = case.get("scheme", {}).get("flux", "gamma")
        m = read_csv(next(self.folder.glob("*.monitor.csv")))
        self.t = m["time"]
        # Dry lines are NaN in the monitor: no water there, height 0.
        self.h = [np.nan_to_num(m[f"height_{k}"], nan=0.0) for k in range(len(GAUGES))]
        self.p = [m[f"wall_p_{k}"] for k in range(len(SENSORS))]
        self.mass = m["mass"]

    def leak(self):
        """(depth [m], time) of the fluid particle deepest inside the box or beyond the tank's
        walls over all outputs; depth 0 where none ever was."""
        worst = (0.0, 0.0)
        with h5py.File(self.h5, "r") as f:
            for g in f["output"].values():
                x = g["x"][:][g["kind"][:] == 0]
                beyond = np.maximum(TANK[0] - x, x - TANK[1]).max(initial=0.0)
                inside = np.minimum(x - BOX[0], BOX[1] - x).min(axis=1).max(initial=0.0)
                depth = max(beyond, inside, 0.0)
                if depth > worst[0]:
                    worst = (float(depth), float(g.attrs["time"]))
        return worst

    def frames(self, times):
        """(time, fluid x, fluid |v|) of the outputs nearest `times`."""
        with h5py.File(self.h5, "r") as f:
            groups = [f["output"][k] for k in sorted(f["output"].keys())]
            have = np.array([g.attrs["time"] for g in groups])
            # A run shorter than the first picture's time shows its last output.
            for t in [t for t in times if t <= have[-1] + 1e-9] or [have[-1]]:
                g = groups[int(np.argmin(np.abs(have - t)))]
                fluid = g["kind"][:] == 0
                yield g.attrs["time"], g["x"][:][fluid], np.linalg.norm(g["v"][:][fluid], axis=1)


def first_above(t, y, level):
    above = np.nonzero(y > level)[0]
    return float(t[above[0]]) if len(above) else math.inf


def measures(run, exp, until):
    inside = exp["t"] <= min(until, run.t[-1])
    te = exp["t"][inside]
    rows = []
    for k, (name, _, column) in enumerate(GAUGES):
        ours = np.interp(te, run.t, run.h[k])
        theirs = exp[column][inside]
        arrival = (first_above(run.t, run.h[k], WET), first_above(te, theirs, WET)) if k < 3 else None
        rows.append(dict(probe=name, arrival=arrival, mean_dh=float(np.mean(np.abs(ours - theirs)))))
    for k in range(4):
        window = run.t <= until
        t, p = run.t[window], run.p[k][window]
        pe = exp[f"p{k + 1}"][inside]
        rows.append(dict(probe=SENSORS[k], impact=(first_above(t, p, IMPACT), first_above(te, pe, IMPACT)),
                         peak=(float(p.max()), float(pe.max())),
                         peak_t=(float(t[np.argmax(p)]), float(te[np.argmax(pe)]))))
    return rows


def table(runs, exp, until):
    lines = ["| run | probe | arrival / impact [s] (exp) | mean abs(h − h_exp) [m] | peak [Pa] (exp) at [s] |",
             "|---|---|---|---|---|"]
    for run in runs:
        drift = abs(run.mass[-1] - run.mass[0]) / run.mass[0]
        for r in measures(run, exp, until):
            when = r.get("arrival") or r.get("impact")
            when = f"{when[0]:.3f} ({when[1]:.3f})" if when else "—"
            dh = f"{r['mean_dh']:.4f}" if "mean_dh" in r else "—"
            peak = (f"{r['peak'][0]:.0f} ({r['peak'][1]:.0f}) at {r['peak_t'][0]:.3f} ({r['peak_t'][1]:.3f})"
                    if "peak" in r else "—")
            lines.append(f"| {run.label} | {r['probe']} | {when} | {dh} | {peak} |")
        lines.append(f"| {run.label} | mass | relative drift {drift:.1e} to t = {run.t[-1]:.3f} | | |")
        depth, when = run.leak()
        lines.append(f"| {run.label} | walls | deepest fluid particle in a wall {depth:.1e} m"
                     + (f" (t = {when:.2f} s)" if depth > 0 else "") + " over the outputs | | |")
    return "\n".join(lines) + "\n"


def plot_panels(runs, exp, t_max, panels, shape, figsize, ylabel, lw, path):
    """One panel per probe: the experiment's column against each run's series.
    `panels` lists (title, experiment column, series of a run)."""
    window = exp["t"] <= t_max
    fig, axes = plt.subplots(*shape, figsize=figsize, sharex=True)
    # Column-major, so that the face sensors fill the first column and the top ones the second.
    for ax, (title, column, series) in zip(axes.T.flat, panels):
        ax.plot(exp["t"][window], exp[column][window], "k-", lw=lw, label="experiment")
        for run in runs:
            w = run.t <= t_max
            ax.plot(run.t[w], series(run)[w], lw=lw, label=run.label)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_series(runs, exp, until, out):
    t_max = min(until, max(r.t[-1] for r in runs)) if until else max(r.t[-1] for r in runs)
    heights = [(f"{name}, x = {x} m", column, lambda run, k=k: run.h[k])
               for k, (name, x, column) in enumerate(GAUGES)]
    # The 2 × 2 grid filled row by row: H1 H2 / H3 H4.
    heights = [heights[k] for k in (0, 2, 1, 3)]
    plot_panels(runs, exp, t_max, heights, (2, 2), (10, 6.5), "h [m]", 1, out / "heights.png")
    pressures = [(f"{name} ({'face' if k < 4 else 'top'})", f"p{k + 1}", lambda run, k=k: run.p[k])
                 for k, name in enumerate(SENSORS)]
    plot_panels(runs, exp, t_max, pressures, (4, 2), (11, 10), "p [Pa]", 0.8, out / "pressures.png")


def box_outline(ax, axes_idx):
    lo, hi = (0.6635, 0.295, 0.0), (0.8245, 0.698, 0.161)
    a, b = axes_idx
    ax.add_patch(plt.Rectangle((lo[a], lo[b]), hi[a] - lo[a], hi[b] - lo[b], fc="0.6", ec="k", lw=0.5))


def plot_pictures(run, out):
    frames = list(run.frames(TIMES))
    if not frames:
        return
    fig, axes = plt.subplots(len(frames), 1, figsize=(9, 1.9 * len(frames)), sharex=True)
    for ax, (t, x, speed) in zip(np.atleast_1d(axes), frames):
        near = np.abs(x[:, 1] - SECTION_Y) < 0.5 * run.dx
        sc = ax.scatter(x[near, 0], x[near, 2], c=speed[near], s=2, cmap="viridis", vmin=0, vmax=4)
        box_outline(ax, (0, 2))
        ax.set_xlim(0, 3.22)
        ax.set_ylim(0, 0.8)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.2f} s, section y = {SECTION_Y}", fontsize=9)
    fig.colorbar(sc, ax=axes, label="|v| [m/s]", shrink=0.6)
    fig.savefig(out / "sections.png", dpi=120, bbox_inches="tight")
    plt.close(fig)

    fig, axes = plt.subplots(len(frames), 1, figsize=(9, 2.9 * len(frames)), sharex=True)
    for ax, (t, x, _) in zip(np.atleast_1d(axes), frames):
        order = np.argsort(x[:, 2])
        sc = ax.scatter(x[order, 0], x[order, 1], c=x[order, 2], s=1, cmap="Blues", vmin=0, vmax=0.6)
        box_outline(ax, (0, 1))
        ax.set_xlim(0, 3.22)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.2f} s, from above", fontsize=9)
    fig.colorbar(sc, ax=axes, label="z [m]", shrink=0.6)
    fig.savefig(out / "plan.png", dpi=100, bbox_inches="tight")
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path)
    p.add_argument("--until", type=float, default=2.0, help="end of the measured window [s]")
    a = p.parse_args()
    runs = [Run(r) for r in a.runs]
    out = a.out or a.runs[0]
    out.mkdir(parents=True, exist_ok=True)
    exp = read_csv(EXPERIMENT)
    text = table(runs, exp, a.until)
    print(text)
    (out / "measures.md").write_text(text)
    plot_series(runs, exp, a.until, out)
    plot_pictures(runs[0], out)
    print(f"wrote {out}/heights.png, pressures.png, sections.png, plan.png, measures.md")


if __name__ == "__main__":
    main()
