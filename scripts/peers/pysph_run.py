#!/usr/bin/env python
"""Run one PySPH 1.0b2 example for the speed-against-error report; write a JSON summary.

Run it with the python of the venv made by scripts/peers/pysph_install.sh:

    $(bash scripts/peers/pysph_install.sh) scripts/peers/pysph_run.py CASE OUT_JSON \
        [--threads N] [--res R] [--tf T] [--outdir DIR] [--no-post]

CASE
  taylor_green  pysph.examples.taylor_green, EDAC scheme, Re = 100, R = --nx (default 50),
                tf default 2. Error: L1 of the speed at the final time,
                mean(| |v| - |v_exact| |) / mean(|v_exact|), computed here from the last output
                file against u = -U e^{bt} cos2πx sin2πy, v = U e^{bt} sin2πx cos2πy,
                b = -8π²ν, ν = 0.01; plus the example's own l1 (results.npz, from its
                post_process) unless --no-post.
  dam_break_tank  the same example and scheme on sphale's tank-impact scene
                (cases/dam_break_tank.toml): a column 2H wide and H = 0.6 m high against the
                left wall of a tank 5.366 H long, c0 = 10 √(2gH), h = 1.33 Δx, R = --res
                = H/Δx (default 40), tf default 0.5688 s (t √(g/H) = 2.3, just before the
                impact). The example's module-level scene (column, tank, c0) is replaced
                before the application is built, and the particles are placed as sphale
                places them: fluid centres at (k + ½) Δx from the walls' faces, four wall
                layers at (k + ½) Δx behind them. Output: the front as for dam_break_2d.
  dam_break_2d  pysph.examples.dam_break_2d, its WCSPH scheme (PEC integrator, adaptive dt),
                R = --dx (default 0.02), tf default 0.3. The shipped example takes particle
                mass and h from its module-level dx = 0.03 whatever --dx says; here they are
                set to m = rho0 dx^2, h = hdx dx from the --dx used (the only change).
                Output: surge front x_front(t) = largest x of a fluid particle centre at
                t = 0, 0.01, 0.02, ... (--front-dt), sampled in memory at the two steps
                bracketing each time and interpolated linearly (no output files).

Timing: first a warm-up child process runs Application.setup() once with the same options,
so that code generation and C++ compilation land in PySPH's cache ($HOME/.pysph) and not in
this process (warmup_s, compiled_in_warmup). setup_s is then this process's
Application.setup() (arguments, particles, NNPS, loading the cached module); solve_s is
Application.solve() alone (including its initial acceleration evaluation), so it never
contains compilation, and peak_rss_mb is not inflated by the compiler. solve_s includes file output and
front sampling; both are timed and reported apart (output_s, front_sampling_s). taylor_green
writes only the initial and final files (--pfreq huge); dam_break_2d writes none
(--disable-output).

Threads: OMP_NUM_THREADS = N; --openmp is passed when N > 1 (N = 1 runs PySPH's serial
Cython code). HOME is pointed at $PYSPH_DIR/home (default: the directory holding the venv) so
that PySPH's generated-code cache stays inside the environment.
"""
import argparse
import json
import os
import resource
import shutil
import sys
import tempfile
import time

CASES = ('taylor_green', 'dam_break_2d', 'dam_break_tank')
FRONT_CASES = ('dam_break_2d', 'dam_break_tank')
# The tank-impact scene (cases/dam_break_tank.toml).
TANK_H, TANK_WIDTH, TANK_LENGTH, TANK_HEIGHT = 0.6, 1.2, 3.2196, 1.8
TANK_T_END = 2.3 / (9.81 / 0.6) ** 0.5
TANK_HDX = 1.33
WALL_LAYERS = 4


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('case', choices=CASES)
    p.add_argument('out_json')
    p.add_argument('--threads', type=int, default=1)
    p.add_argument('--res', type=float, default=None,
                   help='taylor_green: nx (default 50); dam_break_2d: dx (default 0.02)')
    p.add_argument('--tf', type=float, default=None,
                   help='final time (taylor_green 2.0, dam_break_2d 0.3)')
    p.add_argument('--outdir', default=None,
                   help='PySPH output directory (kept); default: a temporary one, removed')
    p.add_argument('--no-post', action='store_true',
                   help="taylor_green: skip the example's own post_process (results.npz)")
    p.add_argument('--front-dt', type=float, default=0.01,
                   help='dam_break_2d: spacing of the reported front series (s)')
    p.add_argument('--no-warmup', action='store_true',
                   help='skip the warm-up setup in a child process (then a cold code cache '
                        'puts compilation into setup_s and its memory into peak_rss_mb)')
    p.add_argument('--setup-only', action='store_true', help=argparse.SUPPRESS)
    return p.parse_args(argv)


ARGS = parse_args()

# Environment first: compyle reads HOME for its code cache and libgomp reads
# OMP_NUM_THREADS when it is loaded.
ENV_DIR = os.environ.get('PYSPH_DIR') or os.path.dirname(os.path.abspath(sys.prefix))
os.environ['HOME'] = os.path.join(ENV_DIR, 'home')
os.makedirs(os.environ['HOME'], exist_ok=True)
os.environ['OMP_NUM_THREADS'] = str(max(1, ARGS.threads))

import numpy as np  # noqa: E402

try:
    import pysph  # noqa: E402
except ImportError:
    sys.exit('pysph is not importable from %s; run this with the python printed by '
             'scripts/peers/pysph_install.sh' % sys.executable)

NU = 0.01      # taylor_green: nu = U L / Re with U = L = 1, Re = 100
U0 = 1.0


def rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def count_cached_modules():
    root = os.path.join(os.environ['HOME'], '.pysph')
    n = 0
    for _dir, _sub, files in os.walk(root):
        n += sum(f.endswith('.so') for f in files)
    return n


class EvalCounter:
    """Counts calls of every AccelerationEval.compute (= right-hand-side evaluations)."""

    def __init__(self, integrator):
        self.n = 0
        for ae in integrator.acceleration_evals:
            orig = ae.compute

            def wrapped(t, dt, _orig=orig):
                self.n += 1
                return _orig(t, dt)
            ae.compute = wrapped


class Timed:
    """Wraps a bound method on an object and sums the wall time spent in it."""

    def __init__(self, obj, name):
        self.s = 0.0
        self.calls = 0
        orig = getattr(obj, name)

        def wrapped(*a, **kw):
            t0 = time.perf_counter()
            try:
                return orig(*a, **kw)
            finally:
                self.s += time.perf_counter() - t0
                self.calls += 1
        setattr(obj, name, wrapped)


def make_app(case, outdir):
    if case == 'taylor_green':
        from pysph.examples.taylor_green import TaylorGreen
        return TaylorGreen(fname='taylor_green', output_dir=outdir)

    from pysph.examples import dam_break_2d as db

    class DamBreak2DMassFixed(db.DamBreak2D):
        """The shipped example, with m and h taken from the --dx actually used."""

        def create_particles(self):
            arrays = super().create_particles()
            for pa in arrays:
                pa.m[:] = db.ro * self.dx ** 2
                pa.h[:] = self.h
            return arrays

    if case == 'dam_break_2d':
        return DamBreak2DMassFixed(fname='dam_break_2d', output_dir=outdir)

    # The example reads its scene from module globals when it builds its scheme.
    db.fluid_column_height, db.fluid_column_width = TANK_H, TANK_WIDTH
    db.container_width, db.container_height = TANK_LENGTH, TANK_HEIGHT
    db.vref = np.sqrt(2 * db.g * TANK_H)
    db.co = 10.0 * db.vref
    db.B = db.co ** 2 * db.ro / db.gamma

    class TankImpact(db.DamBreak2D):
        """The example's WCSPH on the tank scene, with sphale's particle placement."""

        def create_particles(self):
            from pysph.base.utils import get_particle_array
            d = self.dx
            nx, ny = int(round(TANK_WIDTH / d)), int(round(TANK_H / d))
            xf, yf = np.meshgrid((np.arange(nx) + 0.5) * d, (np.arange(ny) + 0.5) * d)
            # Wall layers behind the floor and both end walls; the floor's rows run under
            # the corners. The tank's length is not a multiple of every Δx: the far wall
            # stands at its own position, not on the fluid's lattice.
            depth = (np.arange(WALL_LAYERS) + 0.5) * d
            up = (np.arange(int(TANK_HEIGHT / d)) + 0.5) * d
            n_floor = int(round((TANK_LENGTH + 2 * WALL_LAYERS * d) / d))
            along = np.linspace(-depth[-1], TANK_LENGTH + depth[-1], n_floor)
            walls = [np.meshgrid(along, -depth), np.meshgrid(-depth, up),
                     np.meshgrid(TANK_LENGTH + depth, up)]
            xw = np.concatenate([w[0].ravel() for w in walls])
            yw = np.concatenate([w[1].ravel() for w in walls])
            m = db.ro * d ** 2
            fluid = get_particle_array(name='fluid', x=xf.ravel(), y=yf.ravel(), h=self.h,
                                       m=m, rho=db.ro)
            boundary = get_particle_array(name='boundary', x=xw, y=yw, h=self.h, m=m,
                                          rho=db.ro)
            self.scheme.setup_properties([fluid, boundary])
            return [fluid, boundary]

    return TankImpact(fname='dam_break_tank', output_dir=outdir)


def app_args(a, outdir):
    if a.case == 'taylor_green':
        nx = int(round(a.res if a.res is not None else 50))
        args = ['--scheme', 'edac', '--nx', str(nx), '--re', '100',
                '--tf', repr(a.tf if a.tf is not None else 2.0),
                '--pfreq', str(10 ** 9)]      # only the initial and final dumps
        res = dict(nx=nx, dx=1.0 / nx)
    elif a.case == 'dam_break_2d':
        dx = a.res if a.res is not None else 0.02
        args = ['--scheme', 'wcsph', '--dx', repr(dx),
                '--tf', repr(a.tf if a.tf is not None else 0.3),
                '--disable-output']
        res = dict(dx=dx)
    else:
        h_over_dx = a.res if a.res is not None else 40
        dx = TANK_H / h_over_dx
        args = ['--scheme', 'wcsph', '--dx', repr(dx), '--hdx', repr(TANK_HDX),
                '--tf', repr(a.tf if a.tf is not None else TANK_T_END),
                '--disable-output']
        res = dict(dx=dx, h_over_dx=h_over_dx)
    args += ['-d', outdir, '-q']
    if a.threads > 1:
        args.append('--openmp')
    return args, res


def tg_error_from_file(fname):
    from pysph.solver.utils import load
    data = load(fname)
    pa = data['arrays']['fluid']
    t = float(data['solver_data']['t'])
    x, y, u, v = pa.get('x', 'y', 'u', 'v')
    b = -8.0 * np.pi ** 2 * NU
    f = U0 * np.exp(b * t)
    ue = -f * np.cos(2 * np.pi * x) * np.sin(2 * np.pi * y)
    ve = f * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)
    sp, spe = np.hypot(u, v), np.hypot(ue, ve)
    return dict(
        t_error=t,
        l1_speed=float(np.mean(np.abs(sp - spe)) / np.mean(spe)),
        linf_maxspeed=float(abs(sp.max() - f) / f),
        n_compared=int(len(x)),
        finite=bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v))),
        file=os.path.basename(fname))


def tg_example_l1(app):
    t0 = time.perf_counter()
    app.post_process(app.info_filename)
    post_s = time.perf_counter() - t0
    path = os.path.join(app.output_dir, 'results.npz')
    if not os.path.exists(path):
        return dict(post_s=post_s)
    r = np.load(path)
    return dict(example_l1=float(r['l1'][-1]), example_linf=float(r['linf'][-1]),
                example_p_l1=float(r['p_l1'][-1]), example_t=float(r['t'][-1]),
                post_s=post_s)


def main(a):
    from pysph.sph.integrator import Integrator  # noqa: F401  (import cost outside timing)
    from compyle.config import get_config

    keep = a.outdir is not None
    outdir = os.path.abspath(a.outdir) if keep else tempfile.mkdtemp(prefix='pysph_run_')
    os.makedirs(outdir, exist_ok=True)
    args, res = app_args(a, outdir)
    load0 = os.getloadavg()

    warm_s, warm_compiled, warm_rc = None, None, None
    if not a.no_warmup and not a.setup_only:
        import subprocess
        n_before = count_cached_modules()
        cmd = [sys.executable, os.path.abspath(__file__), a.case, os.devnull,
               '--threads', str(a.threads), '--setup-only']
        if a.res is not None:
            cmd += ['--res', repr(a.res)]
        if a.tf is not None:
            cmd += ['--tf', repr(a.tf)]
        w0 = time.perf_counter()
        warm_rc = subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode
        warm_s = time.perf_counter() - w0
        warm_compiled = count_cached_modules() > n_before

    t0 = time.perf_counter()
    app = make_app(a.case, outdir)
    n_so = count_cached_modules()
    t1 = time.perf_counter()
    app.setup(args)
    t2 = time.perf_counter()
    compiled = count_cached_modules() > n_so
    rss_setup = rss_mb()
    if a.setup_only:
        shutil.rmtree(outdir, ignore_errors=True)
        return 0

    solver = app.solver
    integ = solver.integrator
    evals = EvalCounter(integ)
    out_t = Timed(solver, 'dump_output')

    fl = app.particles[0]
    m0, h0 = float(fl.m[0]), float(fl.h[0])
    front_t, front_x = [], []
    samp = [0.0]
    if a.case in FRONT_CASES:
        fluid = next(pa for pa in app.particles if pa.name == 'fluid')
        front_t.append(float(solver.t))
        front_x.append(float(fluid.x.max()))
        nxt = [a.front_dt]

        def sample_front(s):
            # post-step callback; s.t is still the start of the step just taken. Sample
            # only the steps that end just before and just after each grid time.
            c0 = time.perf_counter()
            t_end = s.t + s.dt
            if t_end >= nxt[0] - 1.5 * s.dt or t_end >= s.tf - 1e-12:
                front_t.append(t_end)
                front_x.append(float(
                    fluid.x[:fluid.get_number_of_particles(real=True)].max()))
                while t_end >= nxt[0] - 1e-12:
                    nxt[0] += a.front_dt
            samp[0] += time.perf_counter() - c0
        solver.add_post_step_callback(sample_front)

    status, err = 'ok', None
    t3 = time.perf_counter()
    try:
        app.solve()
    except Exception as e:          # a blow-up that raises; a segfault kills us instead
        status, err = 'failed', '%s: %s' % (type(e).__name__, e)
    solve_s = time.perf_counter() - t3
    rss_solve = rss_mb()

    parts = {pa.name: int(pa.get_number_of_particles(real=True)) for pa in app.particles}
    ghosts = sum(int(pa.get_number_of_particles()) for pa in app.particles) - sum(parts.values())
    steps = int(solver.count)
    n_eval_steps = evals.n - 1 if steps > 0 else evals.n   # first call: initial_acceleration
    finite = bool(all(np.all(np.isfinite(pa.x)) and np.all(np.isfinite(pa.u))
                      for pa in app.particles))
    if not finite and status == 'ok':
        status = 'nonfinite'

    s = dict(
        code='pysph', code_version=pysph.__version__, case=a.case,
        example='pysph.examples.' + a.case,
        scheme=app.options.scheme, integrator=type(integ).__name__,
        steppers={k: type(v).__name__ for k, v in getattr(integ, 'steppers', {}).items()},
        kernel=type(solver.kernel).__name__,
        resolution=res, particles=sum(parts.values()), particles_by_array=parts,
        ghost_particles=ghosts,
        steps=steps, evaluations=n_eval_steps, evaluations_initial=evals.n - n_eval_steps,
        evaluations_per_step=(n_eval_steps / steps) if steps else None,
        t_final=float(solver.t), tf=float(solver.tf),
        dt_mean=float(solver.t) / steps if steps else None, dt_last=float(solver.dt),
        solve_s=solve_s, setup_s=t2 - t1, import_construct_s=t1 - t0,
        compiled_during_setup=compiled,
        warmup_s=warm_s, compiled_in_warmup=warm_compiled, warmup_rc=warm_rc,
        output_s=out_t.s, output_calls=out_t.calls, front_sampling_s=samp[0],
        solve_s_includes='output_s and front_sampling_s; never code generation',
        particle_steps_per_s=sum(parts.values()) * steps / solve_s if solve_s > 0 else None,
        peak_rss_mb=rss_solve, peak_rss_after_setup_mb=rss_setup,
        threads=a.threads, openmp=bool(get_config().use_openmp),
        omp_num_threads=os.environ['OMP_NUM_THREADS'],
        omp_env={k: v for k, v in os.environ.items() if k.startswith(('OMP_', 'GOMP_'))},
        fluid_m=m0, fluid_h0=h0,
        status=status, error_message=err, finite=finite,
        loadavg_before=list(load0), loadavg_after=list(os.getloadavg()),
        cpu_count=os.cpu_count(), app_args=args,
        outdir=outdir if keep else None,
    )

    if a.case == 'taylor_green':
        files = app.output_files
        if files:
            s['errors'] = tg_error_from_file(files[-1])
            if not a.no_post and status == 'ok':
                s['errors'].update(tg_example_l1(app))
    else:
        ts, xs = np.asarray(front_t), np.asarray(front_x)
        grid = np.arange(0.0, ts[-1] + 1e-9, a.front_dt)
        s['front'] = [[round(float(t), 10), float(x)]
                      for t, x in zip(grid, np.interp(grid, ts, xs))]
        if abs(grid[-1] - ts[-1]) > 1e-9:
            s['front'].append([float(ts[-1]), float(xs[-1])])
        s['front_samples'] = len(ts)
        s['front_note'] = ('x_front = max x of fluid particle centres, sampled at the steps '
                           'ending just before and just after each grid time, linear '
                           'interpolation between them')

    with open(a.out_json, 'w') as f:
        json.dump(s, f, indent=1)
    if not keep:
        shutil.rmtree(outdir, ignore_errors=True)
    brief = {k: s[k] for k in ('case', 'resolution', 'particles', 'steps',
                               'evaluations_per_step', 'setup_s', 'solve_s',
                               'peak_rss_mb', 'status')}
    print('PYSPH_RUN ' + json.dumps(brief))
    return 0 if status == 'ok' else 1


if __name__ == '__main__':
    sys.exit(main(ARGS))
