#!/usr/bin/env python3
"""Plots and measures the two-fluid cases (docs/validation/two_phase.md).

  python3 scripts/plot_two_phase.py rayleigh_taylor RUN_DIR [--out plots]
      interface snapshots (particles coloured by α) at t = 1, 3, 5; the amplitude of the
      interface's first mode, a(t) = −2 Σ ω (1 − α) sin(2πx) / (box width) relative to t = 0,
      and its growth rate (a(0) cosh(σt), the growth from rest) fitted over its linear range
      against viscous linear theory,
      σ = √(A k g + ν²k⁴) − ν k²; the width of the mixed band (0.05 < α < 0.95) in layers
  python3 scripts/plot_two_phase.py lock_exchange RUN_DIR [--out plots]
      both fronts against time and their Froude numbers U/√(g'H) against Härtel et al.'s DNS
  python3 scripts/plot_two_phase.py water_air RUN_DIR [--one-phase DIR] [--out plots]
      the wall sensors' p/(ρ0 g H) against t √(g/H) with Buchner, Lobovsky's band at z = 15 mm
      (sensor `wall_p_4` of the case) and the one-phase run; the second peak's time

RUN_DIR holds one run (the HDF5 file and, for water_air, the monitor CSV) of the case; the
first material is the light fluid (RT), the fresh water (lock exchange), the water (water–air).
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

DATA = Path(__file__).resolve().parent.parent / "docs" / "validation" / "data"


def frames(run):
    """(time, fluid arrays) of every output of the run in RUN_DIR."""
    path = next(Path(run).glob("*.h5"))
    with h5py.File(path, "r") as f:
        for key in sorted(f["output"].keys()):
            g = f["output"][key]
            fluid = g["kind"][:] == 0
            yield g.attrs["time"], {
                name: g[name][:][fluid] for name in ("x", "v", "omega", "alpha", "y", "p")
            }


def mixed_layers(x, alpha, dx, axis):
    """Width of the band of mixed particles (0.05 < α < 0.95) in particle layers: the largest
    count of mixed particles in any column one spacing wide, along `axis`'s normal."""
    mixed = (alpha > 0.05) & (alpha < 0.95)
    if not mixed.any():
        return 0
    columns = np.floor(x[mixed, 1 - axis] / dx).astype(int)
    return int(np.bincount(columns - columns.min()).max())


def rayleigh_taylor(run, out):
    g, rho = 1.0, (1.0, 1.8)
    nu, k = 2.0 / 420.0, 2.0 * math.pi
    atwood = (rho[1] - rho[0]) / (rho[1] + rho[0])
    theory = math.sqrt(atwood * k * g + nu**2 * k**4) - nu * k**2
    times, amplitude, snaps = [], [], {}
    for t, f in frames(run):
        heavy = 1.0 - f["alpha"]
        times.append(t)
        amplitude.append(-2.0 * np.sum(f["omega"] * heavy * np.sin(k * f["x"][:, 0])))
        for target in (1.0, 3.0, 5.0):
            if abs(t - target) < 1e-6:
                snaps[target] = f
    times, amplitude = np.array(times), np.array(amplitude)
    a = np.abs(amplitude)
    # Linear range: from 2 a(0) (past the start-up) to a tenth of the wavelength.
    window = (a > 2.0 * a[0]) & (a < 0.1) & (times > 0.0)
    # Started from rest, a displaced interface grows as a(0) cosh(σt), not a(0) e^(σt): fit
    # arccosh(a/a(0)) = σt through the origin.
    t_fit, y_fit = times[window], np.arccosh(np.maximum(a[window] / a[0], 1.0))
    sigma = float(t_fit @ y_fit / (t_fit @ t_fit)) if window.sum() >= 3 else float("nan")
    print(f"growth rate σ = {sigma:.4f} (theory {theory:.4f}, {100 * (sigma / theory - 1):+.1f} %), "
          f"a(0) cosh(σt) fitted over {window.sum()} outputs")
    dx = np.sqrt(np.median(next(iter(snaps.values()))["omega"])) if snaps else float("nan")
    for t, f in sorted(snaps.items()):
        print(f"t = {t}: mixed band {mixed_layers(f['x'], f['alpha'], dx, 1)} layers")
    fig, axes = plt.subplots(1, len(snaps) + 1, figsize=(4 * (len(snaps) + 1), 5))
    for ax, (t, f) in zip(axes, sorted(snaps.items())):
        ax.scatter(f["x"][:, 0], f["x"][:, 1], c=f["alpha"], s=2, cmap="coolwarm_r", vmin=0, vmax=1)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t}")
    axes[-1].semilogy(times, a, label="sphale")
    axes[-1].semilogy(times, a[0] * np.cosh(theory * times), "k--", label=f"linear theory σ = {theory:.3f}")
    axes[-1].set_xlabel("t")
    axes[-1].set_ylabel("first-mode amplitude")
    axes[-1].legend()
    fig.tight_layout()
    fig.savefig(out / "rayleigh_taylor.png", dpi=120)


def front(x, dx, direction, gate=0.4, height=0.1):
    """Distance from the gate to a current's nose: walking away from the gate in columns 2Δx
    wide, the last column of an unbroken run whose depth of this fluid is at least 0.05 H
    (a particle layer at H/Δx = 20). Lone particles thrown ahead do not count."""
    width = 2.0 * dx
    distance = direction * (x - gate)
    columns = np.floor(distance[distance > 0.0] / width).astype(int)
    depth = np.bincount(columns) * dx * dx / width if columns.size else np.zeros(0)
    run = 0
    while run < depth.size and depth[run] >= 0.05 * height:
        run += 1
    return run * width


def lock_exchange(run, out):
    gp, height = 9.81 * 0.03, 0.1
    scale = math.sqrt(gp * height)
    rows = []
    for t, f in frames(run):
        dx = math.sqrt(np.median(f["omega"]))
        x, fresh = f["x"][:, 0], f["alpha"] > 0.5
        rows.append((t, front(x[fresh], dx, 1.0), front(x[~fresh], dx, -1.0),
                     float(np.linalg.norm(f["v"], axis=1).max())))
    rows = np.array(rows)
    for t, fresh, salt, vmax in rows:
        print(f"t = {t:5.2f}  fresh front {fresh:.3f} m  salt front {salt:.3f} m  max |v| {vmax:.3f} m/s")
    with open(DATA / "hartel_2000_front_speeds_fluidity.csv") as fh:
        reference = {r["boundary"]: float(r["Fr_H"]) for r in csv.DictReader(l for l in fh if not l.startswith("#"))}
    for col, name in ((1, "fresh (top)"), (2, "salt (bottom)")):
        window = (rows[:, col] > 0.05) & (rows[:, col] < 0.3)
        if window.sum() >= 3:
            speed = np.polyfit(rows[window, 0], rows[window, col], 1)[0]
            print(f"{name} front: U = {speed:.5f} m/s, Fr_H = {speed / scale:.4f} "
                  f"(Härtel free-slip {reference['free_slip']}, no-slip {reference['no_slip']})")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(rows[:, 0] * scale / height, rows[:, 1] / height, label="fresh front")
    ax.plot(rows[:, 0] * scale / height, rows[:, 2] / height, label="salt front")
    for name, fr in reference.items():
        ax.plot(rows[:, 0] * scale / height, fr * rows[:, 0] * scale / height, "--", label=f"Härtel {name} Fr = {fr}")
    ax.set_xlabel("t √(g'H)/H")
    ax.set_ylabel("distance from the gate / H")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "lock_exchange.png", dpi=120)


def monitor(run):
    path = next(Path(run).glob("*.monitor.csv"))
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def water_air(run, one_phase, out):
    h, rho, g = 0.6, 1000.0, 9.81
    m = monitor(run)
    tau = m["time"] * math.sqrt(g / h)
    scale = rho * g * h
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(tau, m["wall_p_0"] / scale, label="water–air, 0.2 H")
    if "wall_p_4" in m:
        ax.plot(tau, m["wall_p_4"] / scale, label="water–air, z = 15 mm × H/0.3")
    band = np.genfromtxt(DATA / "lobovsky_2014_sensor2_z15mm_percentiles.csv", delimiter=",", comments="#", names=True)
    ax.fill_between(band["T"], band["p25"], band["p975"], color="0.8", label="Lobovsky 2.5–97.5 %, z = 15 mm")
    if one_phase:
        m1 = monitor(one_phase)
        ax.plot(m1["time"] * math.sqrt(g / h), m1["wall_p_0"] / scale, ":", label="one phase, 0.2 H")
    late = tau > 5.0
    if late.any():
        k = np.argmax(np.where(late, m["wall_p_0"], -np.inf))
        print(f"second peak at 0.2 H: t √(g/H) = {tau[k]:.3f}, p/(ρ0 g H) = {m['wall_p_0'][k] / scale:.3f}")
    ax.set_xlabel("t √(g/H)")
    ax.set_ylabel("p / (ρ0 g H)")
    ax.set_xlim(0, 8)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "dam_break_water_air.png", dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", choices=["rayleigh_taylor", "lock_exchange", "water_air"])
    parser.add_argument("run")
    parser.add_argument("--one-phase")
    parser.add_argument("--out", default="plots")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.case == "rayleigh_taylor":
        rayleigh_taylor(args.run, out)
    elif args.case == "lock_exchange":
        lock_exchange(args.run, out)
    else:
        water_air(args.run, args.one_phase, out)


if __name__ == "__main__":
    main()
