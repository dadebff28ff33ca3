"""Benchmark (not a test): cost of `sim.step()` called from Python against the `sphale` CLI on
the same ~50k-particle shock tube, same thread count, same steps. Prints particle-steps/s of
both and their ratio; runs alternate so machine noise hits both.

    python scripts/bench_python_overhead.py [--threads 2] [--steps 100] [--repeats 2]
"""

import argparse
import re
import subprocess
import time
from pathlib import Path

import sphale

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = {
    "resolution.dx": 0.0025,
    "domain.max": [2.0, 0.08],
    "fluid.0.max": [2.0, 0.08],
    "fluid.0.region.0.max": [0.0, 0.08],
}


def python_rate(threads, steps):
    sim = sphale.Simulation(sphale.Case.from_toml(ROOT / "cases" / "shock_tube.toml", overrides=OVERRIDES), threads=threads)
    start = time.perf_counter()
    for _ in range(steps):
        sim.step()
    wall = time.perf_counter() - start
    return len(sim) * steps / wall, len(sim), sim.time


def cli_rate(threads, t_end, out):
    sets = [f"--set={k}={str(v).replace(' ', '')}" for k, v in OVERRIDES.items()]
    result = subprocess.run(
        [ROOT / "target" / "release" / "sphale", "run", ROOT / "cases" / "shock_tube.toml", "--out", out, "--quiet",
         "--threads", str(threads), f"--set=time.end={t_end!r}", "--set=time.output_interval=1.0", *sets],
        check=True, capture_output=True, text=True,
    )
    return float(re.search(r"([0-9.e+-]+) particle-steps/s", result.stderr.split("done:")[1]).group(1))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    py, cli = [], []
    for _ in range(args.repeats):
        rate, n, t_end = python_rate(args.threads, args.steps)
        py.append(rate)
        cli.append(cli_rate(args.threads, t_end, "/tmp/sphale-bench"))
    best_py, best_cli = max(py), max(cli)
    print(f"{n} particles, {args.steps} steps, {args.threads} threads")
    print(f"python sim.step(): {best_py:.4e} particle-steps/s (runs: {', '.join(f'{r:.3e}' for r in py)})")
    print(f"sphale CLI:        {best_cli:.4e} particle-steps/s (runs: {', '.join(f'{r:.3e}' for r in cli)})")
    print(f"python / CLI = {best_py / best_cli:.3f}")


if __name__ == "__main__":
    main()
