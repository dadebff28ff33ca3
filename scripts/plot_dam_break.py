#!/usr/bin/env python3
"""Plots the wall-and-gravity cases (docs/validation/hydrostatic_tank.md, dam_break_column.md,
dam_break_tank.md) against the reference data.

Reads the runs of scripts/dam_break_study.sh (runs/walls/<case>_<flux>/: HDF5 + monitor CSV)
and writes, for every flux found:
  hydrostatic_tank.png   pressure against ρ0 g (H − y) at the end, and max |v| / √(gH) over time
  dam_break_column.png   surge front Z = x/a against T = t √(2g/a) with the three experiments
                         and the Ritter bound Z = 1 + 2T
  dam_break_tank.png     p/(ρ0 g H) at the downstream-wall sensors against t √(g/H) with Buchner
                         (0.2 H) and Lobovsky (z = 3, 30, 80 mm) — the raw sensor signal, no
                         smoothing — and the front before impact
  dam_break_tank_snapshots_<flux>.png   particles coloured by pressure at t √(g/H) = 2, 4, 6, 8
and prints the goals table (front times, impact onset, mean pressure 3.3–5, second peak,
noise of the raw signal, the rise at each sensor against the experiment at that height).

  python3 scripts/plot_dam_break.py [runs/walls] --out plots/
"""
import argparse
import csv
import math
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

G, RHO0 = 9.81, 1000.0
REFDATA = Path(__file__).resolve().parent.parent / "docs" / "validation" / "data"
# Where the tank impact's second peak is looked for, t √(g/H) (docs/validation/dam_break_tank.md).
SECOND_PEAK = (5.3, 7.0)
STYLE = {"gamma": ("γ-SPH-ALE", "-"), "hllc": ("MUSCL-HLLC", "--")}


def monitor(run):
    files = list(run.glob("*.monitor.csv"))
    if not files:
        return None
    with open(files[0]) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else None


def reference(name):
    """(x, y) columns of a refdata CSV (lines starting with # are comments, then a header)."""
    rows = [line.split(",") for line in open(REFDATA / name) if line[:1].isdigit()]
    data = np.array(rows, dtype=float)
    return data[:, 0], data[:, 1]


def runs(root, case):
    """flux -> run directory, for the runs of `case` that have a monitor file."""
    found = {}
    for flux in STYLE:
        d = root / f"{case}_{flux}"
        if d.is_dir() and monitor(d) is not None:
            found[flux] = d
    return found


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


def first_time(t, y, level):
    hit = np.nonzero(y >= level)[0]
    return t[hit[0]] if len(hit) else math.nan


def impact_measures(t, p):
    """The measures of docs/validation/dam_break_tank.md for a raw probe signal p(t) (both
    dimensionless): impact onset (first p > 0.25), mean over 3.3 < t < 5, time of the largest
    value in 5.3 < t < 7 (the second peak), and the noise: rms of p about its running mean over
    0.2 in 3.3 < t < 5."""
    late = (t > SECOND_PEAK[0]) & (t < SECOND_PEAK[1])
    second = t[late][np.argmax(p[late])] if late.any() else math.nan
    window = (t > 3.3) & (t < 5.0)
    mean = p[window].mean() if window.any() else math.nan
    running = np.array([p[np.abs(t - s) < 0.1].mean() for s in t[window]])
    noise = np.sqrt(np.mean((p[window] - running) ** 2)) if window.any() else math.nan
    return first_time(t, p, 0.25), mean, second, noise


def hydrostatic(root, out):
    found = runs(root, "hydrostatic_tank")
    if not found:
        return
    fig, (ax_p, ax_v) = plt.subplots(1, 2, figsize=(11, 4.5))
    depth = 1.0
    for flux, d in found.items():
        label, ls = STYLE[flux]
        with h5py.File(next(d.glob("*.h5")), "r") as f:
            groups = [f["output"][k] for k in sorted(f["output"])]
            times, vmax = [], []
            for g in groups:
                fluid = g["kind"][:] == 0
                times.append(g.attrs["time"])
                vmax.append(np.linalg.norm(g["v"][:][fluid], axis=1).max())
            last = groups[-1]
            fluid = last["kind"][:] == 0
            y, p = last["x"][:][fluid, 1], last["p"][:][fluid]
        ax_p.plot(p / (RHO0 * G * depth), y, ".", ms=2, label=f"{label}, t√(g/H) = {times[-1] * math.sqrt(G):.0f}")
        ax_v.semilogy(np.array(times) * math.sqrt(G), np.array(vmax) / math.sqrt(G * depth), ls, label=label)
    yy = np.linspace(0, depth, 50)
    ax_p.plot(1 - yy, yy, "k-", lw=1, label="ρ0 g (H − y)")
    ax_p.set(xlabel="p / (ρ0 g H)", ylabel="y / H", title="hydrostatic tank: pressure")
    ax_v.axhline(1e-3, color="k", lw=0.8, ls=":", label="goal 1e-3")
    ax_v.set(xlabel="t √(g/H)", ylabel="max |v| / √(gH)", title="hydrostatic tank: residual motion")
    for ax in (ax_p, ax_v):
        ax.legend(fontsize=8)
    save(fig, out / "hydrostatic_tank.png")


def column(root, out):
    found = runs(root, "dam_break_column")
    if not found:
        return
    a = 0.146
    scale = math.sqrt(2 * G / a)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    sets = [
        ("koshizuka_oka_1996_exp_pysph.csv", "Koshizuka & Oka 1996 (exp.)", "o"),
        ("martin_moyce_n2_a1.125in_pysph.csv", "Martin & Moyce, a = 1.125 in", "s"),
        ("martin_moyce_n2_a2.25in_pysph.csv", "Martin & Moyce, a = 2.25 in", "^"),
    ]
    bands = {2.0: [], 3.0: [], 3.6: []}
    for name, label, marker in sets:
        t, z = reference(name)
        ax.plot(t, z, marker, mfc="none", color="k", label=label)
        for level in bands:
            bands[level].append(np.interp(level, z, t))
    print("\ncolumn collapse: time T = t √(2g/a) at which the front reaches Z")
    print("| run | Z = 2 | Z = 3 | Z = 3.6 | max Z − (1 + 2T) |")
    print("|---|---|---|---|---|")
    print("| experiments ± 5 % | " + " | ".join(
        f"{0.95 * min(b):.2f} – {1.05 * max(b):.2f}" for b in bands.values()) + " | — |")
    for flux, d in found.items():
        label, ls = STYLE[flux]
        m = monitor(d)
        t, z = m["time"] * scale, m["front_x"] / a
        ax.plot(t, z, ls, label=label)
        times = [first_time(t, z, level) for level in bands]
        print(f"| {label} | " + " | ".join(f"{x:.3f}" for x in times) + f" | {np.max(z - 1 - 2 * t):.3f} |")
    tt = np.linspace(0, 1.5, 10)
    ax.plot(tt, 1 + 2 * tt, "k:", lw=0.8, label="Ritter, Z = 1 + 2T")
    ax.set(xlabel="T = t √(2g/a)", ylabel="Z = x_front / a", xlim=(0, 3.5), ylim=(1, 4.2),
           title="column collapse, n² = 2")
    ax.legend(fontsize=8)
    save(fig, out / "dam_break_column.png")


def tank(root, out):
    found = runs(root, "dam_break_tank")
    if not found:
        return
    h = 0.6
    scale = math.sqrt(G / h)
    # Wall sensors (the wall's load per area, crates/core/src/sensors.rs); the case file also
    # has the fluid's own pressure at 0.2 H (p_0), drawn faintly for comparison.
    probes = [("wall_p_0", "0.2 H", "buchner_2002_pressure_pysph.csv", "Buchner 2002"),
              ("wall_p_1", "z = 3 mm·H/0.3", "lobovsky_2014_sensor1_z3mm_pysph.csv", "Lobovsky 2014 s1"),
              ("wall_p_2", "z = 30 mm·H/0.3", "lobovsky_2014_sensor3_z30mm_pysph.csv", "Lobovsky 2014 s3"),
              ("wall_p_3", "z = 80 mm·H/0.3", "lobovsky_2014_sensor4_z80mm_pysph.csv", "Lobovsky 2014 s4")]
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    print("\ntank impact, wall sensor at 0.2 H on the downstream wall, against t √(g/H)")
    print("| run | onset (p > 0.25) | mean p, 3.3–5.0 | second peak (5.3–7) | noise rms, 3.3–5.0 |")
    print("|---|---|---|---|---|")
    print("| goal | 2.35 – 2.65 | 0.47 – 0.61 | 5.6 – 6.2 | — |")
    tb, pb = reference("buchner_2002_pressure_pysph.csv")
    print(f"| Buchner 2002 | {first_time(tb, pb, 0.25):.2f} | {pb[(tb > 3.3) & (tb < 5)].mean():.3f} | "
          f"{impact_measures(tb, pb)[2]:.2f} | — |")
    for ax, (col, where, ref, ref_label) in zip(axes.flat, probes):
        t, p = reference(ref)
        ax.plot(t, p, "ko", ms=3, mfc="none", label=ref_label)
        for flux, d in found.items():
            label, ls = STYLE[flux]
            m = monitor(d)
            ax.plot(m["time"] * scale, m[col] / (RHO0 * G * h), ls, lw=0.8, label=label)
            if col == "wall_p_0" and "p_0" in m:
                ax.plot(m["time"] * scale, m["p_0"] / (RHO0 * G * h), ls, lw=0.5, alpha=0.4,
                        label=f"{label}, fluid pressure at the wall")
        ax.set(title=f"downstream wall, {where}", ylabel="p / (ρ0 g H)", ylim=(-0.2, 2.0))
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("t √(g/H)")
    for flux, d in found.items():
        m = monitor(d)
        t, p = m["time"] * scale, np.nan_to_num(m["wall_p_0"] / (RHO0 * G * h))
        onset, mean, second, noise = impact_measures(t, p)
        print(f"| {STYLE[flux][0]} | {onset:.3f} | {mean:.3f} | {second:.3f} | {noise:.3f} |")
    # The rise at every sensor height against the experiment at that height: Lobovsky's
    # sensors bracket Buchner's 0.2 H (0.1 H and 0.27 H), so they tell a late rise at 0.2 H
    # from a late flow.
    print("\ntank impact, rise (first p > 0.25 ρ0gH) at each wall sensor, t √(g/H)")
    print("| sensor | experiment | " + " | ".join(STYLE[f][0] for f in found) + " |")
    print("|---|---|" + "---|" * len(found))
    series = [monitor(d) for d in found.values()]
    for col, where, ref, ref_label in probes:
        t, p = reference(ref)
        ours = [first_time(m["time"] * scale, m[col] / (RHO0 * G * h), 0.25) for m in series]
        print(f"| {where} | {first_time(t, p, 0.25):.2f} ({ref_label}) | "
              + " | ".join(f"{x:.3f}" for x in ours) + " |")
    save(fig, out / "dam_break_tank.png")
    for flux, d in found.items():
        snapshots(d, flux, scale, out)


def snapshots(run, flux, scale, out):
    try:
        f = h5py.File(next(run.glob("*.h5")), "r")
    except OSError as e:  # a run still writing holds the file's lock
        print(f"skipping snapshots of {run}: {e}")
        return
    with f:
        groups = [f["output"][k] for k in sorted(f["output"])]
        times = np.array([g.attrs["time"] for g in groups]) * scale
        fig, axes = plt.subplots(2, 2, figsize=(12, 5.5))
        for ax, target in zip(axes.flat, (2, 4, 6, 8)):
            k = int(np.argmin(abs(times - target)))
            if abs(times[k] - target) > 0.15:
                ax.set_visible(False)
                continue
            g = groups[k]
            x, kind, p = g["x"][:], g["kind"][:], g["p"][:]
            wall, fluid = kind == 1, kind == 0
            ax.scatter(x[wall, 0], x[wall, 1], s=0.3, c="0.6")
            sc = ax.scatter(x[fluid, 0], x[fluid, 1], s=0.5, c=p[fluid] / (RHO0 * G * 0.6), cmap="viridis",
                            vmin=0, vmax=1.5)
            ax.set(aspect="equal", title=f"{STYLE[flux][0]}, t √(g/H) = {times[k]:.1f}")
            ax.set_xticks([])
            ax.set_yticks([])
        fig.colorbar(sc, ax=axes, shrink=0.8, label="p / (ρ0 g H)")
        name = out / f"dam_break_tank_snapshots_{flux}.png"
        fig.savefig(name, dpi=120)
        print(f"wrote {name}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="?", default="runs/walls", type=Path)
    parser.add_argument("--out", default=Path("plots"), type=Path)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    hydrostatic(args.runs, args.out)
    column(args.runs, args.out)
    tank(args.runs, args.out)


if __name__ == "__main__":
    main()
