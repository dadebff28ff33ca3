#!/usr/bin/env python3
"""Speed against error: sphale's schemes and PySPH on the same scenes, in one run.

    python3 scripts/bench.py                       # the full ladder (about an hour on 2 cores)
    python3 scripts/bench.py --quick               # two resolutions per case (~10 min)
    python3 scripts/bench.py --quick --full dam_break_pysph   # ... but the whole dam-break ladder
    python3 scripts/bench.py --cases taylor_green,dam_break_pysph --no-peer
    python3 scripts/bench.py --cases dam_break_tank --schemes gamma,hllc,hllc_lm --threads 1
    python3 scripts/bench.py --cases dam_break_pysph --resolutions 0.01 --repeat 3   # rounds, for ratios
    python3 scripts/bench.py --plot-only           # redraw from OUT/bench.csv
    python3 scripts/bench.py --scaling             # cost per particle-step and memory, 7k–1M, 2D and 3D

Every point is one run in its own process (so its peak memory is its own), timed around the
stepping alone: particles, steps, right-hand-side evaluations, wall seconds, particle-steps/s,
particle-evaluations/s, pair interactions/s, peak resident memory and the case's error measure:

  taylor_green     L1 velocity error at t = 2, mean | |v| − |v_exact| | / mean |v_exact|
                   (PySPH's measure), against the analytic decaying vortex
  shock_tube       L1 density error mean |ρ − ρ_exact| / (ρL − ρR) over x ∈ [−1, 1] at t c0 = 0.6
                   against the exact Riemann solution
  rotating_patch   kinetic-energy loss at t ω = 1 (the exact flow keeps its energy)
  dam_break_pysph  surge front against Koshizuka & Oka's experiment: mean |Z − Z_exp| over
                   their points with T = t √(2g/a) ≤ 2.7 (t ≤ 0.3 s)
  dam_break_tank   the tank impact's surge front before the impact (T = t √(g/H) ≤ 2.3)
                   against TrixiParticles' converged H/Δx = 400 run (WCSPH): mean |x_f − x_ref|/H
                   over its samples, a convergence measure

PySPH (scripts/peers/pysph_install.sh builds it into target/peers/pysph on first use) runs its
own examples on the same scenes at matched resolutions: `taylor_green` with EDAC, its best
scheme there, and `dam_break_2d` with WCSPH, on its own scene and on the tank's
(scripts/peers/pysph_run.py); the same error measures are taken from its output.
Output in OUT (default target/bench): bench.csv, bench.md (the table) and one log-log PNG of
error against wall time per case. The machine is shared: quote ratios from one run.
`--repeat N` runs the points of each case and resolution N times in alternating rounds (each
code once per round, so that the host's drift over minutes falls on all of them alike) and adds
to bench.md each scheme's wall time against the peer's in the same round, with the median over
the rounds; the plots then take each point's median wall time.

--scaling times PySPH's dam-break scene at 6.8k, 24k, 0.2M and 1M particles and the 3D SPHERIC
dam break (cases/dam_break_3d_obstacle.toml) at 32k, 83k, 0.22M and 1.05M particles, on 1 and 2
threads: after two warm-up steps, 20 steps of each scheme; it writes scaling.csv and scaling.md
with the cost per particle-step and per pair interaction, the neighbour searches among those
steps and the peak resident memory of the process (the Python interpreter and numpy included,
about 40 MB). `--dimensions 2` or `3` runs one of the two; `--quick` the two smallest sizes
of each (2D 6.8k and 24k, 3D 32k and 83k particles: a few minutes).
"""

import argparse
import csv
import json
import math
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PEER_DIR = Path(os.environ.get("PYSPH_DIR", ROOT / "target" / "peers" / "pysph"))
KO_DATA = ROOT / "docs" / "validation" / "data" / "koshizuka_oka_1996_exp_pysph.csv"
FLUXES = ("gamma", "hllc")
# The schemes a point can name: a flux and the scheme settings that go with it. hllc_lm is
# MUSCL-HLLC with Thornber et al.'s low-Mach velocity reconstruction (`scheme.low_mach`).
SCHEMES = {"gamma": {"scheme.flux": "gamma"}, "hllc": {"scheme.flux": "hllc"},
           "hllc_lm": {"scheme.flux": "hllc", "scheme.low_mach": True}}
# Resolutions: full ladder, and the --quick subset.
LADDER = {
    "taylor_green": ([25, 50, 100], [25, 50]),  # L/Δx
    "shock_tube": ([100, 200, 400], [100, 200]),  # 1/Δx
    "rotating_patch": ([25, 50, 100], [25, 50]),  # L/Δx
    "dam_break_pysph": ([0.04, 0.02, 0.01], [0.04, 0.02]),  # Δx [m]
    "dam_break_tank": ([10, 20, 40, 80], [20, 40]),  # H/Δx
}
# The PySPH example run on each case's scene (scripts/peers/pysph_run.py).
PEER_CASES = {"taylor_green": "taylor_green", "dam_break_pysph": "dam_break_2d",
              "dam_break_tank": "dam_break_tank"}
TRIXI_REF = ROOT / "docs" / "validation" / "data" / "trixiparticles_wcsph_400_dambreak2d.csv"
# The tank impact's front is compared up to here (the front reaches the wall at T ≈ 2.36).
TANK_T_END = 2.3
# Δx of the scaling runs: 2D on PySPH's scene (fluid particles 2 m² / Δx², walls besides),
# 3D on the SPHERIC dam break (32k, 83k, 0.22M and 1.05M particles with its walls).
SCALING_DX = {2: ("dam_break_pysph", [0.02, 0.01, 0.0031, 0.0014]),
              3: ("dam_break_3d_obstacle", [0.042, 0.0275, 0.0185, 0.01])}
SCALING_STEPS = 20
SCALING_FIELDS = ["dimension", "scheme", "threads", "particles", "steps", "searches", "wall_s",
                  "ns_per_particle_step", "pairs_per_s", "ns_per_pair", "peak_rss_mb",
                  "bytes_per_particle"]
FIELDS = [
    "case", "code", "scheme", "resolution", "particles", "steps", "evaluations",
    "wall_s", "particle_steps_per_s", "particle_evals_per_s", "pairs_per_s",
    "peak_rss_mb", "error", "round",
]


# ----------------------------------------------------------------------------- sphale points
def taylor_green_error(x, v, t, nu=0.01, speed=1.0):
    """PySPH's L1 measure of |v| against the decaying Taylor–Green vortex on [0, 1]²."""
    k = 2.0 * math.pi
    decay = math.exp(-2.0 * nu * k * k * t)
    u = -speed * decay * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1])
    w = speed * decay * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])
    exact = np.hypot(u, w)
    return float(np.mean(np.abs(np.linalg.norm(v, axis=1) - exact)) / np.mean(exact))


def ko_front_error(t, front, a=1.0, g=9.81):
    """Mean |Z − Z_exp| over Koshizuka & Oka's points inside the run (Z = x/a, T = t√(2g/a))."""
    data = np.loadtxt(KO_DATA, delimiter=",", comments="#", skiprows=3)
    T = np.asarray(t) * math.sqrt(2.0 * g / a)
    Z = np.asarray(front) / a
    inside = data[:, 0] <= T[-1] + 1e-9
    return float(np.mean(np.abs(np.interp(data[inside, 0], T, Z) - data[inside, 1])))


def tank_front_error(t, front, dx, h=0.6, g=9.81):
    """Mean |x_f − x_ref| / H over the reference's samples with T = t √(g/H) ≤ TANK_T_END.
    Both fronts are the leading particle's centre plus half its spacing (the reference's
    Δx = H/400), so that resolutions compare where the water ends, not where centres sit."""
    ref = np.loadtxt(TRIXI_REF, delimiter=",", comments="#", skiprows=5)
    T = np.asarray(t) * math.sqrt(g / h)
    inside = (ref[:, 0] <= min(T[-1], TANK_T_END) + 1e-9)
    ours = np.interp(ref[inside, 0], T, (np.asarray(front) + 0.5 * dx) / h)
    return float(np.mean(np.abs(ours - (ref[inside, 1] + 0.5 / 400))))


def sphale_case(name, flux, res):
    import sphale

    path = ROOT / "cases" / f"{name}.toml"
    over = dict(SCHEMES[flux])
    if name in ("taylor_green", "rotating_patch"):
        over["resolution.dx"] = 1.0 / res
    elif name == "shock_tube":
        dx = 1.0 / res
        width = 12 * dx  # the periodic strip holds 3 kernel supports
        over.update({"resolution.dx": dx, "domain.max": [2.0, width], "fluid.0.max": [2.0, width],
                     "fluid.0.region.0.max": [0.0, width]})
    elif name in ("dam_break_pysph", "dam_break_3d_obstacle"):
        over["resolution.dx"] = res
    elif name == "dam_break_tank":
        over["resolution.dx"] = 0.6 / res
        over["time.end"] = TANK_T_END / math.sqrt(9.81 / 0.6)
    if name == "rotating_patch":
        over["time.end"] = 1.0
    return sphale.Case.from_toml(path, overrides=over)


def run_sphale(name, flux, res, threads):
    import sphale

    case = sphale_case(name, flux, res)
    sim = sphale.Simulation(case, threads=threads)
    n = len(sim)
    ke0 = sim.diagnostics()["kinetic_energy"]
    front = []
    fronts = ("dam_break_pysph", "dam_break_tank")
    if name in fronts:
        record = lambda s: front.append((s.time, float(s.positions[s.kind == 0][:, 0].max())))
        record(sim)
    start = time.perf_counter()
    if name in fronts:
        sim.run(every=0.005, callback=record)
    else:
        sim.run()
    wall = time.perf_counter() - start
    if name == "taylor_green":
        error = taylor_green_error(sim.positions, sim.velocity, sim.time)
    elif name == "shock_tube":
        x, rho = sim.positions[:, 0], sim.density
        inside = np.abs(x) <= 1.0
        exact, _ = sphale.exact_riemann(x[inside] / sim.time, 1000.0, 10.0, 7.0, 1100.0, 1000.0)
        error = float(np.mean(np.abs(rho[inside] - exact)) / 100.0)
    elif name == "rotating_patch":
        error = 1.0 - sim.diagnostics()["kinetic_energy"] / ke0
    elif name == "dam_break_tank":
        t, z = zip(*front)
        error = tank_front_error(t, z, 0.6 / res)
    else:
        t, z = zip(*front)
        error = ko_front_error(t, z)
    return dict(particles=n, steps=sim.steps, evaluations=sim.evaluations,
                pair_evaluations=sim.pair_evaluations, wall_s=wall, error=error)


def run_scaling(dimension, flux, dx, threads):
    import sphale

    sim = sphale.Simulation(sphale_case(SCALING_DX[dimension][0], flux, dx), threads=threads)
    n = len(sim)
    for _ in range(2):
        sim.step()
    searches, pairs = sim.neighbour_searches, sim.pair_evaluations
    start = time.perf_counter()
    for _ in range(SCALING_STEPS):
        sim.step()
    wall = time.perf_counter() - start
    pairs = sim.pair_evaluations - pairs
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
    return dict(particles=n, steps=SCALING_STEPS, searches=sim.neighbour_searches - searches,
                wall_s=wall, ns_per_particle_step=1e9 * wall / (n * SCALING_STEPS),
                pairs_per_s=pairs / wall, ns_per_pair=1e9 * wall / pairs,
                peak_rss_mb=rss / 2**20, bytes_per_particle=rss / n)


def point(spec):
    """One point, run in this (child) process; returns its row."""
    name, code, scheme, res, threads = (spec[k] for k in ("case", "code", "scheme", "resolution", "threads"))
    if name == "scaling":
        return run_scaling(spec["dimension"], scheme, res, threads)
    if code == "sphale":
        out = run_sphale(name, scheme, res, threads)
    else:
        out = run_pysph(name, res, threads)
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    if code == "pysph":
        out["peak_rss_mb"] = out.pop("peer_rss_mb")
    return out


# ------------------------------------------------------------------------------ PySPH points
def peer_python():
    """The peer's python, installed on first use (~5 min on 2 cores)."""
    out = subprocess.run(["bash", str(ROOT / "scripts" / "peers" / "pysph_install.sh")], check=True,
                         env={**os.environ, "PYSPH_DIR": str(PEER_DIR)}, capture_output=True, text=True)
    return Path(out.stdout.strip().splitlines()[-1])


def run_pysph(name, res, threads):
    py = peer_python()
    out = ROOT / "target" / "bench" / "pysph" / f"{name}_{res}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    case = PEER_CASES[name]
    # A passive OpenMP wait: with libgomp's spinning default PySPH's 2-thread runs are several
    # times slower whenever anything else runs on a 2-core machine.
    subprocess.run([str(py), str(ROOT / "scripts" / "peers" / "pysph_run.py"), case, str(out),
                    "--threads", str(threads), "--res", str(res)], check=True,
                   env={**os.environ, "PYSPH_DIR": str(PEER_DIR), "OMP_WAIT_POLICY": "PASSIVE"},
                   stdout=subprocess.DEVNULL)
    r = json.loads(out.read_text())
    if name == "taylor_green":
        error = r["errors"]["l1_speed"]
    else:
        t, z = zip(*r["front"])
        error = (tank_front_error(t, z, r["resolution"]["dx"]) if name == "dam_break_tank"
                 else ko_front_error(t, z))
    return dict(particles=r["particles"], steps=r["steps"], evaluations=r["evaluations"],
                pair_evaluations=None, wall_s=r["solve_s"], error=error, peer_rss_mb=r["peak_rss_mb"])


# ------------------------------------------------------------------------------------ driver
def plan(cases, quick, full_cases, peer, schemes, resolutions=None, repeat=1):
    """The points in the order they run: per case and resolution, `repeat` rounds of each
    scheme and then the peer. `resolutions` (strings as given) keeps only those."""
    points = []
    for name in cases:
        full, short = LADDER[name]
        for res in short if quick and name not in full_cases else full:
            if resolutions and not any(float(r) == res for r in resolutions):
                continue
            for rnd in range(1, repeat + 1):
                for flux in schemes:
                    points.append(dict(case=name, code="sphale", scheme=flux, resolution=res, round=rnd))
                if peer and name in PEER_CASES:
                    scheme = "edac" if name == "taylor_green" else "wcsph"
                    points.append(dict(case=name, code="pysph", scheme=scheme, resolution=res, round=rnd))
    return points


def medians(rows):
    """One row per case, code, scheme and resolution: the round with the median wall time."""
    groups = {}
    for r in rows:
        groups.setdefault((r["case"], r["code"], r["scheme"], r["resolution"]), []).append(r)
    return [sorted(g, key=lambda r: float(r["wall_s"]))[(len(g) - 1) // 2] for g in groups.values()]


def ratio_table(rows):
    """Markdown: each sphale scheme's wall time over the peer's of the same round, by case and
    resolution, and the median of those ratios (empty without peer points)."""
    lines = []
    for case, res in sorted({(r["case"], r["resolution"]) for r in rows}, key=str):
        at = [r for r in rows if r["case"] == case and r["resolution"] == res]
        peer = {r["round"]: float(r["wall_s"]) for r in at if r["code"] == "pysph"}
        for scheme in sorted({r["scheme"] for r in at if r["code"] == "sphale"}):
            ours = {r["round"]: float(r["wall_s"]) for r in at if r["code"] == "sphale" and r["scheme"] == scheme}
            rounds = sorted(set(ours) & set(peer), key=int)
            if not rounds:
                continue
            q = [ours[k] / peer[k] for k in rounds]
            each = ", ".join(f"{ours[k]:.3g} / {peer[k]:.3g} s = {x:.2f}" for k, x in zip(rounds, q))
            lines.append(f"| {case} | {res} | {scheme} | {each} | {float(np.median(q)):.2f} |")
    if not lines:
        return ""
    return ("\n\nWall time against PySPH's in the same round (sphale / PySPH):\n\n"
            "| case | resolution | scheme | by round | median |\n|---|---|---|---|---|\n"
            + "\n".join(lines) + "\n")


def row(spec, out):
    r = {**spec, **out}
    n, wall = r["particles"], max(r["wall_s"], 1e-9)
    r["particle_steps_per_s"] = n * r["steps"] / wall
    r["particle_evals_per_s"] = n * r["evaluations"] / wall
    pe = r.pop("pair_evaluations", None)
    r["pairs_per_s"] = pe / wall if pe else ""
    return {k: r.get(k, "") for k in FIELDS}


def child(spec):
    """Runs one point in its own process (its peak memory is its own); None if it failed."""
    proc = subprocess.run([sys.executable, __file__, "--point", json.dumps(spec)],
                          capture_output=True, text=True)
    line = [l for l in proc.stdout.splitlines() if l.startswith("POINT ")]
    if proc.returncode != 0 or not line:
        print(f"FAILED {spec}: {proc.stderr.strip().splitlines()[-1:]}", flush=True)
        return None
    return json.loads(line[0][6:])


def scaling(out, header, dimensions, sizes):
    rows = []
    for dim, flux in ((d, f) for d in dimensions for f in FLUXES):
        for dx in SCALING_DX[dim][1][:sizes]:
            for threads in (1, 2):
                r = child(dict(case="scaling", code="sphale", scheme=flux, resolution=dx,
                               threads=threads, dimension=dim))
                if r is None:
                    continue
                r = {"dimension": dim, "scheme": flux, "threads": threads, **r}
                rows.append(r)
                print(" ".join(f"{k}={fmt(r[k])}" for k in SCALING_FIELDS), flush=True)
    with open(out / "scaling.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=SCALING_FIELDS)
        w.writeheader()
        w.writerows(rows)
    with open(out / "scaling.md", "w") as f:
        f.write(header + "\n\n| " + " | ".join(SCALING_FIELDS) + " |\n|" + "---|" * len(SCALING_FIELDS) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r[k]) for k in SCALING_FIELDS) + " |\n")
    print(f"wrote {out / 'scaling.csv'} and {out / 'scaling.md'}")


def header(threads):
    load = os.getloadavg()
    return (f"Measured {time.strftime('%Y-%m-%d')} on {platform.node()} ({os.cpu_count()} cores, "
            f"{threads} threads; load average at the end {load[0]:.2f}); "
            f"`python3 scripts/bench.py {' '.join(sys.argv[1:])}`.")


def fmt(v):
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 1e4 else f"{v:.3e}"
    return str(v)


def write_markdown(rows, path, header):
    with open(path, "w") as f:
        f.write(header + "\n\n")
        f.write("| " + " | ".join(FIELDS) + " |\n|" + "---|" * len(FIELDS) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r[k]) for k in FIELDS) + " |\n")
        f.write(ratio_table(rows))


def plot(rows, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = {"taylor_green": "Taylor–Green, L1 |v| at t = 2",
              "shock_tube": "shock tube, L1 ρ / (ρL − ρR)",
              "rotating_patch": "rotating patch, KE loss at tω = 1",
              "dam_break_pysph": "PySPH dam break, front vs Koshizuka & Oka",
              "dam_break_tank": "tank impact, front vs H/Δx = 400 (T ≤ 2.3)"}
    rows = medians(rows)
    for name in sorted({r["case"] for r in rows}):
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for (code, scheme) in sorted({(r["code"], r["scheme"]) for r in rows if r["case"] == name}):
            pts = sorted((float(r["wall_s"]), abs(float(r["error"])), r["resolution"]) for r in rows
                         if r["case"] == name and r["code"] == code and r["scheme"] == scheme)
            style = "o-" if code == "sphale" else "s--"
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, label=f"{code} {scheme}")
            for w, e, res in pts:
                ax.annotate(str(res), (w, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("error")
        ax.set_title(labels.get(name, name), fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / f"{name}.png", dpi=120)
        plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", default=",".join(LADDER), help="comma-separated subset of " + ", ".join(LADDER))
    p.add_argument("--quick", action="store_true", help="the two coarsest resolutions only")
    p.add_argument("--full", default="", help="with --quick: cases that still run their whole ladder")
    p.add_argument("--no-peer", action="store_true", help="skip PySPH")
    p.add_argument("--schemes", default=",".join(FLUXES),
                   help="comma-separated subset of " + ", ".join(SCHEMES) + " (default: gamma,hllc)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--resolutions", default="", help="comma-separated: only these rungs of the ladder (as in LADDER)")
    p.add_argument("--repeat", type=int, default=1, help="alternating rounds of every point (default 1)")
    p.add_argument("--out", type=Path, default=ROOT / "target" / "bench")
    p.add_argument("--plot-only", action="store_true")
    p.add_argument("--scaling", action="store_true", help="cost per particle-step and memory, 7k to 1M particles")
    p.add_argument("--dimensions", default="2,3", help="with --scaling: 2, 3 or 2,3 (default)")
    p.add_argument("--point", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.point:
        print("POINT " + json.dumps(point(json.loads(a.point))), flush=True)
        return
    a.out.mkdir(parents=True, exist_ok=True)
    csv_path = a.out / "bench.csv"
    if a.plot_only:
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
        plot(rows, a.out)
        return
    if a.scaling:
        dims = [int(d) for d in a.dimensions.split(",") if d]
        if any(d not in SCALING_DX for d in dims):
            sys.exit(f"error: --dimensions: {a.dimensions!r}; give 2, 3 or 2,3")
        scaling(a.out, header("1 and 2"), dims, 2 if a.quick else None)
        return
    cases = [c for c in a.cases.split(",") if c]
    unknown = [c for c in cases if c not in LADDER]
    if unknown:
        sys.exit(f"error: --cases: unknown case {unknown[0]!r}; choose from {', '.join(LADDER)}")
    schemes = [s for s in a.schemes.split(",") if s]
    unknown = [s for s in schemes if s not in SCHEMES]
    if unknown:
        sys.exit(f"error: --schemes: unknown scheme {unknown[0]!r}; choose from {', '.join(SCHEMES)}")
    if a.repeat < 1:
        sys.exit(f"error: --repeat: {a.repeat}; give 1 or more rounds")
    resolutions = [r for r in a.resolutions.split(",") if r]
    try:
        [float(r) for r in resolutions]
    except ValueError:
        sys.exit(f"error: --resolutions: {a.resolutions!r}; give numbers from the ladder, e.g. 0.01")
    points = plan(cases, a.quick, a.full.split(","), not a.no_peer, schemes, resolutions, a.repeat)
    if not points:
        sys.exit(f"error: --resolutions {a.resolutions!r} matches no rung of {', '.join(cases)} "
                 f"({'; '.join(f'{c}: {LADDER[c][0]}' for c in cases)})")
    rows = []
    for spec in points:
        spec["threads"] = a.threads
        out = child(spec)
        if out is None:
            continue
        r = row({k: v for k, v in spec.items() if k != "threads"}, out)
        rows.append(r)
        print(" ".join(f"{k}={fmt(r[k])}" for k in FIELDS), flush=True)
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            w.writerows(rows)
    write_markdown(rows, a.out / "bench.md", header(a.threads))
    plot(rows, a.out)
    print(f"wrote {csv_path}, {a.out / 'bench.md'} and the plots in {a.out}")


if __name__ == "__main__":
    main()
