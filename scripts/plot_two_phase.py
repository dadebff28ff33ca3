#!/usr/bin/env python3
"""Plots and measures the two-fluid cases (docs/validation/two_phase.md).

  python3 scripts/plot_two_phase.py rayleigh_taylor RUN_DIR [--out plots]
      interface snapshots (particles coloured by α) at t = 1, 3, 5 (those of the run); the
      amplitude of the interface's first mode, a(t) = −2 Σ ω (1 − α) sin(2πx) / (box width),
      and its growth rate fitted over the linear range (a = c₊ e^(σt) + c₋ e^(−σt) from t = 0.5
      to a = 0.1) against viscous linear theory for two fluids of the same ν (the positive root
      of the interface conditions' determinant, docs/validation/two_phase.md); the width of the
      mixed band (0.05 < α < 0.95) in layers. For the growth rate run
      cases/rayleigh_taylor_linear.toml, whose box holds the sine as one of its modes.
  python3 scripts/plot_two_phase.py lock_exchange RUN_DIR [--out plots]
      both fronts against time and their Froude numbers U/√(g'H) against Härtel et al.'s DNS
      (the last output's particles coloured by α above them); the spread of the particle
      volumes ω/Δx² per output and, in lock_exchange_volumes.png, α and ω/Δx² at three times
  python3 scripts/plot_two_phase.py water_air RUN_DIR [--one-phase DIR] [--out plots]
      the wall sensors' p/(ρ0 g H) against t √(g/H) with Lobovsky's band at z = 15 mm (sensor
      `wall_p_4` of the case) and the one-phase run (cases/dam_break_tank.toml); the second
      peak's time at every sensor, the share of 3.3–5 inside the band, and the front, onset and
      mean load against the one-phase run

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

# The tank impact's measures, shared with the one-fluid runs (docs/validation/dam_break_tank.md).
from plot_dam_break import SECOND_PEAK, impact_measures  # noqa: E402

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


def viscous_growth_rate(k, g, rho_light, rho_heavy, nu):
    """Linear growth rate σ of a wave k on a heavy fluid resting on a light one, both
    unbounded and of kinematic viscosity ν: in each fluid w(z) = A e^(∓kz) + B e^(∓qz),
    q² = k² + σ/ν; the interface keeps w, ∂w/∂z and the tangential stress continuous and
    balances the normal stress against the displaced weight. σ makes that 4 × 4 system
    singular (bisection on its determinant). ν → 0 gives √(A k g); ρ_light → 0 the single
    fluid's (σ + 2νk²)² − 4ν²k³q = gk; large ν the Stokes rate Δρ g / (2k(μ₁ + μ₂))."""

    def det(s):
        q = math.sqrt(k * k + s / nu)
        m1, m2 = rho_light * nu, rho_heavy * nu
        buoyancy = (rho_heavy - rho_light) * g / s
        return np.linalg.det(np.array([
            [1.0, 1.0, -1.0, -1.0],
            [k, q, k, q],
            [2 * m1 * k * k, m1 * (q * q + k * k), -2 * m2 * k * k, -m2 * (q * q + k * k)],
            [(-rho_light * s * k - 2 * m1 * k**3) / k**2 + buoyancy,
             (-rho_light * s * q + m1 * (q**3 - 3 * k * k * q)) / k**2 + buoyancy,
             (-rho_heavy * s * k - 2 * m2 * k**3) / k**2,
             (-rho_heavy * s * q + m2 * (q**3 - 3 * k * k * q)) / k**2],
        ]))

    atwood = (rho_heavy - rho_light) / (rho_heavy + rho_light)
    lo, hi = 1e-9, 1.0001 * math.sqrt(atwood * k * g)  # viscosity only slows the growth
    if det(lo) * det(hi) > 0:
        raise ValueError("no growing mode found")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if det(lo) * det(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def growth_fit(times, a):
    """(σ, window) of a = c₊ e^(σt) + c₋ e^(−σt) fitted to the amplitude in relative error over
    its linear range: from t = 0.5 (past the start's adjustment of the particle lattice to the
    displaced interface) to a = 0.1 (k a = 0.6). From rest c₊ = c₋ (a cosh); viscosity and the
    start leave them free."""
    window = (times >= 0.5) & (a < 0.1)
    if window.sum() < 5:
        return float("nan"), window
    t, y = times[window], a[window]
    best = (math.inf, float("nan"))
    for s in np.linspace(0.2, 2.0, 3601):
        basis = np.stack([np.exp(s * t), np.exp(-s * t)], 1) / y[:, None]
        c, *_ = np.linalg.lstsq(basis, np.ones_like(y), rcond=None)
        best = min(best, (float(np.sum((basis @ c - 1.0) ** 2)), s))
    return best[1], window


def rayleigh_taylor(run, out):
    g, rho = 1.0, (1.0, 1.8)
    nu, k = 2.0 / 420.0, 2.0 * math.pi
    theory = viscous_growth_rate(k, g, rho[0], rho[1], nu)
    times, amplitude, snaps = [], [], {}
    for t, f in frames(run):
        heavy = 1.0 - f["alpha"]
        times.append(t)
        amplitude.append(-2.0 * np.sum(f["omega"] * heavy * np.sin(k * f["x"][:, 0])))
        for target in (1.0, 3.0, 5.0):
            if abs(t - target) < 1e-6:
                snaps[target] = f
    order = np.argsort(times)
    times, a = np.array(times)[order], np.abs(np.array(amplitude))[order]
    sigma, window = growth_fit(times, a)
    print(f"growth rate σ = {sigma:.4f} (viscous linear theory {theory:.4f}, {100 * (sigma / theory - 1):+.1f} %), "
          f"fitted over {window.sum()} outputs")
    dx = np.sqrt(np.median(next(iter(snaps.values()))["omega"])) if snaps else float("nan")
    for t, f in sorted(snaps.items()):
        print(f"t = {t}: mixed band {mixed_layers(f['x'], f['alpha'], dx, 1)} layers")
    fig, axes = plt.subplots(1, len(snaps) + 1, figsize=(4 * (len(snaps) + 1), 5))
    for ax, (t, f) in zip(axes, sorted(snaps.items())):
        ax.scatter(f["x"][:, 0], f["x"][:, 1], c=f["alpha"], s=2, cmap="coolwarm_r", vmin=0, vmax=1)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t}")
    axes[-1].semilogy(times, a, label="sphale")
    if window.any():
        t1 = times[window][-1]
        axes[-1].semilogy(times, a[window][-1] * np.exp(theory * (times - t1)), "k--", label=f"e^(σt), linear theory σ = {theory:.3f}")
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
    rows, snaps = [], []
    last = None
    for t, f in frames(run):
        last = (t, f)
        if not snaps:
            # The lattice's volume: ω changes only by the pairs' mass and volume exchanges.
            cell = float(np.median(f["omega"]))
        dx = math.sqrt(np.median(f["omega"]))
        x, fresh = f["x"][:, 0], f["alpha"] > 0.5
        volume = f["omega"] / cell
        # The closed channel's volume, 8H × H: Σω beyond it is the volume equation's drift,
        # and the mean pressure falls with it by ρc² ΔV/V (docs/theory.md §10.3).
        rows.append((t, front(x[fresh], dx, 1.0), front(x[~fresh], dx, -1.0),
                     float(np.linalg.norm(f["v"], axis=1).max()), volume.min(), volume.max(),
                     f["omega"].sum() / (8 * height * height) - 1,
                     np.average(f["p"], weights=f["omega"]),
                     # The particles within Δx of the lid and of the floor: their mean volume.
                     volume[f["x"][:, 1] > height - dx].mean(), volume[f["x"][:, 1] < dx].mean()))
        snaps.append((t, f["x"], f["alpha"], volume))
    rows = np.array(rows)
    for t, fresh, salt, vmax, vol_min, vol_max, drift, p_mean, lid, floor in rows:
        print(f"t = {t:5.2f}  fresh front {fresh:.3f} m  salt front {salt:.3f} m  max |v| {vmax:.3f} m/s"
              f"  ω/Δx² {vol_min:.2f}–{vol_max:.2f} (lid row {lid:.2f}, floor row {floor:.2f})"
              f"  Σω/(8H²) − 1 {drift:+.2e}  mean p {p_mean:.0f} Pa")
    with open(DATA / "hartel_2000_front_speeds_fluidity.csv") as fh:
        reference = {r["boundary"]: float(r["Fr_H"]) for r in csv.DictReader(l for l in fh if not l.startswith("#"))}
    for col, name in ((1, "fresh (top)"), (2, "salt (bottom)")):
        window = (rows[:, col] > 0.05) & (rows[:, col] < 0.3)
        if window.sum() >= 3:
            speed = np.polyfit(rows[window, 0], rows[window, col], 1)[0]
            print(f"{name} front: U = {speed:.5f} m/s, Fr_H = {speed / scale:.4f} "
                  f"(Härtel free-slip {reference['free_slip']}, no-slip {reference['no_slip']})")
    fig, (snap, ax) = plt.subplots(2, 1, figsize=(8, 6.5), gridspec_kw={"height_ratios": [1, 2]})
    t, f = last
    snap.scatter(f["x"][:, 0], f["x"][:, 1], c=f["alpha"], s=0.5, cmap="coolwarm_r", vmin=0, vmax=1, lw=0)
    snap.set_aspect("equal")
    snap.set_title(f"t = {t:g} s: fresh (α = 1, blue) and salt (red)")
    ax.plot(rows[:, 0] * scale / height, rows[:, 1] / height, label="fresh front")
    ax.plot(rows[:, 0] * scale / height, rows[:, 2] / height, label="salt front")
    for name, fr in reference.items():
        ax.plot(rows[:, 0] * scale / height, fr * rows[:, 0] * scale / height, "--", label=f"Härtel {name} Fr = {fr}")
    ax.set_xlabel("t √(g'H)/H")
    ax.set_ylabel("distance from the gate / H")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "lock_exchange.png", dpi=120)
    shown = [snaps[k] for k in sorted({len(snaps) // 2, (5 * len(snaps)) // 7, len(snaps) - 1})]
    fig, axes = plt.subplots(len(shown), 2, figsize=(12, 1.9 * len(shown)), squeeze=False)
    for (t, x, alpha, volume), (left, right) in zip(shown, axes):
        left.scatter(x[:, 0], x[:, 1], c=alpha, s=0.3, cmap="coolwarm_r", vmin=0, vmax=1, lw=0)
        left.set_title(f"t = {t:g} s: α")
        dots = right.scatter(x[:, 0], x[:, 1], c=volume, s=0.3, cmap="magma", lw=0,
                             norm=matplotlib.colors.LogNorm(vmin=0.25, vmax=4.0))
        right.set_title(f"ω/Δx² ({volume.min():.2f}–{volume.max():.2f})")
        fig.colorbar(dots, ax=right, fraction=0.03)
        for a in (left, right):
            a.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(out / "lock_exchange_volumes.png", dpi=110)


def monitor(run):
    path = next(Path(run).glob("*.monitor.csv"))
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def running_mean(tau, p, width=0.2):
    return np.array([p[np.abs(tau - s) < 0.5 * width].mean() for s in tau])


def smoothed_onset(tau, p):
    """The first T at which the running mean of p over 0.1 in T exceeds 0.25 (tests/two_phase.rs)."""
    above = running_mean(tau, p, width=0.1) > 0.25
    return float(tau[np.argmax(above)]) if above.any() else math.inf


def smoothed_peak(tau, p):
    """The T of the largest 0.1-wide running mean of p in 5.3 < T < 7 (tests/common's
    `smoothed_peak`): the breaker's re-entry read through single particles' spikes. The largest
    sample moved from 5.68 to 6.53 at one sensor when only the step sequence changed."""
    late = (tau > SECOND_PEAK[0]) & (tau < SECOND_PEAK[1])
    return float(tau[late][np.argmax(running_mean(tau, p, width=0.1)[late])])


def lobovsky_band():
    """Lobovsky's 2.5 / 50 / 97.5 % percentiles at z = 15 mm: columns T, low, median, high."""
    with open(DATA / "lobovsky_2014_sensor2_z15mm_percentiles.csv") as fh:
        rows = [line.split(",") for line in fh if not line.startswith("#")][1:]
    data = np.array(rows, dtype=float)
    return {"T": data[:, 0], "low": data[:, 1], "median": data[:, 2], "high": data[:, 3]}


def water_air(run, one_phase, out):
    """The goals of docs/validation/two_phase.md (water–air): the breaker's second peak in 5.6–6.2 at 0.2 H and at Lobovsky's
    sensors; the load through 3.3–5 at z = 15 mm (scaled) inside his band; before the breaker's
    impact, the front and the wall load within 5 % of the one-phase run."""
    h, rho, g = 0.6, 1000.0, 9.81
    m = monitor(run)
    tau = m["time"] * math.sqrt(g / h)
    scale = rho * g * h
    sensors = [("wall_p_0", "0.2 H"), ("wall_p_1", "3 mm"), ("wall_p_2", "30 mm"),
               ("wall_p_3", "80 mm"), ("wall_p_4", "15 mm")]
    print(f"second peak ({SECOND_PEAK[0]} < t √(g/H) < {SECOND_PEAK[1]}; goal 5.6–6.2): largest sample, largest 0.1-wide running mean")
    for col, where in sensors:
        if col in m:
            p = m[col] / scale
            print(f"  {col} ({where}{' × H/0.3' if 'mm' in where else ''}): "
                  f"{impact_measures(tau, p)[2]:.3f}, {smoothed_peak(tau, p):.3f}")
    band = lobovsky_band()
    if "wall_p_4" in m:
        w = (tau >= 3.3) & (tau <= 5.0)
        lo, hi = np.interp(tau[w], band["T"], band["low"]), np.interp(tau[w], band["T"], band["high"])
        raw = m["wall_p_4"][w] / scale
        smooth = running_mean(tau, m["wall_p_4"] / scale)[w]
        inside = lambda y: float(np.mean((y >= lo) & (y <= hi)))
        print(f"z = 15 mm × H/0.3, 3.3–5: {100 * inside(raw):.0f} % of the samples inside Lobovsky's "
              f"2.5–97.5 % band, {100 * inside(smooth):.0f} % of the 0.2-wide running mean; mean "
              f"{raw.mean():.3f} (band median {np.interp(tau[w], band['T'], band['median']).mean():.3f})")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(tau, m["wall_p_0"] / scale, label="water–air, 0.2 H")
    if "wall_p_4" in m:
        ax.plot(tau, m["wall_p_4"] / scale, label="water–air, z = 15 mm × H/0.3")
    ax.fill_between(band["T"], band["low"], band["high"], color="0.8", label="Lobovsky 2.5–97.5 %, z = 15 mm")
    if one_phase:
        m1 = monitor(one_phase)
        tau1 = m1["time"] * math.sqrt(g / h)
        ax.plot(tau1, m1["wall_p_0"] / scale, ":", label="one phase, 0.2 H")
        print("before the breaker's impact, water–air against one phase:")
        for at in (1.0, 1.5, 2.0):
            # Distance the front has run from the column's face (2 H) at t √(g/H) = at.
            ours = np.interp(at, tau, m["front_x"]) - 2 * h
            theirs = np.interp(at, tau1, m1["front_x"]) - 2 * h
            print(f"  front at {at}: {ours / h:.3f} H against {theirs / h:.3f} H run ({100 * (ours / theirs - 1):+.1f} %)")
        ours, theirs = (impact_measures(t, q["wall_p_0"] / scale) for t, q in ((tau, m), (tau1, m1)))
        for k, what in ((0, "onset at 0.2 H (first sample p > 0.25)"), (1, "mean at 0.2 H over 3.3–5")):
            print(f"  {what}: {ours[k]:.3f} against {theirs[k]:.3f} ({100 * (ours[k] / theirs[k] - 1):+.1f} %)")
        # The first sample above 0.25 is one particle's spike: it moved by 4 % when the one-fluid
        # tank's step changed from cfl 0.5 to 0.4; the running mean's crossing by 1 %.
        a, b = (smoothed_onset(t, q["wall_p_0"] / scale) for t, q in ((tau, m), (tau1, m1)))
        print(f"  onset at 0.2 H (0.1-wide running mean > 0.25): {a:.3f} against {b:.3f} ({100 * (a / b - 1):+.1f} %)")
        print(f"  second peak at 0.2 H: one phase {theirs[2]:.3f}")
    ax.set_xlabel("t √(g/H)")
    ax.set_ylabel("p / (ρ0 g H)")
    ax.set_xlim(0, 8)
    ax.set_ylim(-0.2, 3.0)  # the impact's spikes go beyond; the band and the late loads are the point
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
