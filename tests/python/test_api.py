"""The Python API over the sphale engine: cases, arrays, stepping, output, errors."""

import gc
import os
import signal
import subprocess
import sys
import threading
import tomllib
from pathlib import Path

import numpy as np
import pytest

import sphale

ROOT = Path(__file__).resolve().parents[2]
SHOCK_TUBE = ROOT / "cases" / "shock_tube.toml"
# A coarse shock tube: 4 × 0.12 at Δx = 0.01, 4800 particles.
COARSE = {
    "resolution.dx": 0.01,
    "domain.max": [2.0, 0.12],
    "fluid.0.max": [2.0, 0.12],
    "fluid.0.region.0.max": [0.0, 0.12],
}

BOX = {
    "name": "box",
    "dimension": 2,
    "domain": {"min": [0.0, 0.0], "max": [1.0, 1.0], "periodic": [True, True]},
    "resolution": {"dx": 0.1},
    "eos": {"type": "tait", "rho0": 1000.0, "c0": 10.0},
    "time": {"end": 0.05, "output_interval": 0.01},
    "fluid": [{"min": [0.0, 0.0], "max": [1.0, 1.0]}],
}


def sphale_binary() -> Path:
    path = Path(os.environ.get("SPHALE_BIN", ROOT / "target" / "release" / "sphale"))
    assert path.exists(), f"{path} not found: build it with `cargo build --release` (scripts/test.sh does)"
    return path


def test_from_toml_applies_overrides():
    case = sphale.Case.from_toml(SHOCK_TUBE, overrides=COARSE)
    assert case.name == "shock_tube" and case.dimension == 2
    assert len(sphale.Simulation(case)) == 400 * 12
    assert "0.01" in case.to_toml()
    assert case.output_times[0] == 0.0 and case.output_times[-1] == case.end_time


def test_from_dict_round_trips_through_toml():
    case = sphale.Case.from_dict(BOX)
    again = sphale.Case.from_dict(tomllib.loads(case.to_toml()))
    assert again.to_toml() == case.to_toml()
    assert len(sphale.Simulation(again)) == 100


@pytest.mark.parametrize(
    "change, key",
    [
        ({"resolution.dx": -0.1}, "resolution.dx"),
        ({"resolution.spacing": 2}, "spacing"),
        ({"domain.max": [1.0, 0.0]}, "domain.max"),
        ({"fluid.0.max": [2.0, 1.0]}, "outside the domain"),
    ],
)
def test_bad_input_raises_case_error_with_the_cli_message(change, key):
    with pytest.raises(sphale.CaseError) as err:
        sphale.Case.from_dict(BOX, overrides=change)
    assert isinstance(err.value, ValueError)
    assert key in str(err.value)


def test_bad_file_and_toml_name_the_file(tmp_path):
    with pytest.raises(sphale.CaseError, match="cannot read the case file"):
        sphale.Case.from_toml(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("dimension = = 2\n")
    with pytest.raises(sphale.CaseError, match=r"bad\.toml:1: invalid TOML"):
        sphale.Case.from_toml(bad)


def test_cli_and_python_messages_agree(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SHOCK_TUBE.read_text().replace("dx = 0.0025", "dx = -1.0"))
    cli = subprocess.run([sphale_binary(), "check", bad], capture_output=True, text=True)
    with pytest.raises(sphale.CaseError) as err:
        sphale.Case.from_toml(bad)
    assert cli.returncode == 2
    assert str(err.value) in cli.stderr


def random_particles(n_side=10, seed=1):
    rng = np.random.default_rng(seed)
    dx = 1.0 / n_side
    grid = (np.stack(np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="ij"), -1).reshape(-1, 2) + 0.5) * dx
    positions = np.mod(grid + rng.uniform(-0.3, 0.3, grid.shape) * dx, 1.0)
    velocity = rng.uniform(-0.2, 0.2, grid.shape)
    density = 1000.0 * (1.0 + 0.01 * rng.uniform(-1, 1, len(grid)))
    return positions, velocity, density


def test_particles_from_arrays_conserve_mass_and_momentum():
    box = dict(BOX, fluid=[])
    positions, velocity, density = random_particles()
    case = sphale.Case.from_dict(box).with_particles(positions, velocity=velocity, density=density)
    sim = sphale.Simulation(case, threads=2)
    assert np.array_equal(sim.positions, positions)
    assert np.array_equal(sim.density, density)
    assert np.allclose(sim.volume, 0.01)
    start = sim.diagnostics()
    scale = np.sum(sim.mass * np.linalg.norm(sim.velocity, axis=1))
    sim.step(300)
    end = sim.diagnostics()
    assert sim.steps == 300 and sim.time > 0 and sim.dt > 0
    assert abs(end["mass"] - start["mass"]) <= 1e-12 * start["mass"]
    assert np.linalg.norm(end["momentum"] - start["momentum"]) <= 1e-12 * scale
    assert abs(np.sum(sim.mass) - end["mass"]) <= 1e-12 * end["mass"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"positions": np.zeros((5, 3))}, "positions"),
        ({"positions": np.full((2, 2), 0.5), "density": np.ones(3)}, "density"),
        ({"positions": np.array([[0.5, 1.5]])}, "outside the domain"),
        ({"positions": np.full((1, 2), 0.5), "density": [-1.0]}, "positive"),
        ({"positions": np.array([[0.5, 0.5], [0.2, 0.3], [0.5, 0.5]])}, "particles 0 and 2 are at the same position"),
    ],
)
def test_bad_arrays_raise_case_error(kwargs, message):
    with pytest.raises(sphale.CaseError, match=message):
        sphale.Case.from_dict(BOX).with_particles(**kwargs)


def test_arrays_have_shapes_dtypes_and_are_copies():
    sim = sphale.Simulation(sphale.Case.from_dict(BOX))
    n = len(sim)
    assert sim.positions.shape == (n, 2) and sim.positions.dtype == np.float64
    assert sim.velocity.shape == (n, 2)
    for field in ("density", "pressure", "volume", "mass"):
        arr = getattr(sim, field)
        assert arr.shape == (n,) and arr.dtype == np.float64, field
    assert sim.ids.dtype == np.uint64 and np.array_equal(sim.ids, np.arange(n))
    assert sim.kind.dtype == np.uint8 and not sim.kind.any()
    rho = sim.density
    rho[:] = -1.0
    assert (sim.density > 0).all(), "writing into a returned array must not touch the simulation"
    x = sim.positions
    del sim
    gc.collect()
    assert np.isfinite(x).all() and x.shape == (n, 2)


def test_steering_setters():
    sim = sphale.Simulation(sphale.Case.from_dict(BOX))
    v = np.zeros((len(sim), 2))
    v[:, 0] = 0.5
    sim.velocity = v
    assert np.array_equal(sim.velocity, v)
    with pytest.raises(ValueError, match="velocity"):
        sim.velocity = np.zeros((3, 2))
    with pytest.raises(ValueError, match="density"):
        sim.density = -np.ones(len(sim))


def test_last_step_names_the_limit_that_set_it():
    """The geometric rule with the measured C (on a lattice the lattice value, 2.07 for
    Wendland C2 at h/Δx 1.33; larger on a jittered set) or, with `geometric_constant =
    "lattice"`, 2.07 whatever the set (and none measured); then the β term's limit
    1.5 h/(C βU) once βU is large (docs/theory.md §2.6, §9.3)."""
    h, c_geom = 1.33 * 0.1, 2.07
    sim = sphale.Simulation(sphale.Case.from_dict(dict(BOX, scheme={"flux": "gamma"})))
    assert sim.last_step is None
    sim.step(1)
    s = sim.last_step
    assert s["limit"] == "rule" and s["dt"] == sim.dt
    assert s["c_geom"] == pytest.approx(c_geom, rel=5e-3)
    assert s["dt"] == pytest.approx(0.3 * h / (c_geom * s["c_max"]), rel=5e-3)
    assert s["dt_positivity"] > s["dt"]
    # A set jittered by 30 % Δx: the measured C grows and the step with it shrinks; the lattice
    # rule ignores it.
    lattice = sphale.Simulation(sphale.Case.from_dict(BOX)).positions
    jittered = lattice + np.random.default_rng(7).uniform(-0.03, 0.03, lattice.shape)
    for rule in ("measured", "lattice"):
        case = dict(BOX, scheme={"flux": "gamma"}, time=dict(BOX["time"], geometric_constant=rule))
        sim = sphale.Simulation(sphale.Case.from_dict(case).with_particles(jittered))
        sim.step(1)
        s = sim.last_step
        if rule == "measured":
            assert s["c_geom"] > 1.05 * c_geom
            used = s["c_geom"]
        else:
            # Not measured: the stage skips the square root per pair that C costs.
            assert s["c_geom"] is None
            used = c_geom
        assert s["dt"] == pytest.approx(0.3 * h / (used * s["c_max"]), rel=5e-3), rule
    case = dict(BOX, scheme={"flux": "gamma", "beta": 200.0})
    sim = sphale.Simulation(sphale.Case.from_dict(case))
    v = np.zeros((len(sim), 2))
    v[:, 0] = 0.5
    sim.velocity = v
    sim.step(1)
    s = sim.last_step
    assert s["limit"] == "dissipation"
    assert s["dt"] == pytest.approx(1.5 * h / (c_geom * 200.0 * 0.5), rel=5e-3)


def test_neighbour_search_is_renewed_once_particles_have_moved_half_the_skin():
    """A uniform stream: the cell search runs at the first step and then exactly at the steps
    that begin with some particle more than half the skin (0.05 × 2h) from where the last
    search saw it; the other evaluations filter their neighbours from its candidates. Fifteen
    forward-Euler steps, one evaluation each, before the first reordering by cell (step 16)."""
    h = 1.33 * 0.1
    limit = 0.05 * 2 * h
    case = dict(BOX, scheme={"flux": "gamma"}, time=dict(BOX["time"], integrator="euler"))
    sim = sphale.Simulation(sphale.Case.from_dict(case))
    v = np.zeros((len(sim), 2))
    v[:, 0] = 2.0
    sim.velocity = v
    searched, expected, renewed = None, 0, 0
    for _ in range(15):
        x = sim.positions
        # Displacements in the periodic unit box, by the minimum image.
        if searched is None or ((((x - searched + 0.5) % 1.0 - 0.5) ** 2).sum(axis=1) > limit**2).any():
            searched, expected = x, expected + 1
        sim.step(1)
        assert sim.neighbour_searches == expected, sim.steps
        renewed = expected
    assert sim.evaluations == 15
    assert 3 <= renewed < 8


def test_run_calls_back_and_stops_when_asked():
    sim = sphale.Simulation(sphale.Case.from_dict(BOX))
    seen = []
    assert sim.run(until=0.03, every=0.01, callback=lambda s: seen.append(s.time))
    assert np.allclose(seen, [0.01, 0.02, 0.03], rtol=0, atol=1e-15)
    sim2 = sphale.Simulation(sphale.Case.from_dict(BOX))
    assert not sim2.run(every=0.01, callback=lambda s: False)
    assert sim2.time == pytest.approx(0.01)


def test_same_numbers_as_the_cli(tmp_path):
    overrides = [f"--set={k}={v}" for k, v in COARSE.items()]
    cli_out = tmp_path / "cli"
    subprocess.run(
        [sphale_binary(), "run", SHOCK_TUBE, "--out", cli_out, "--threads", "1", "--quiet", "--set=time.end=0.01", "--set=time.output_interval=0.005", *[o.replace(" ", "") for o in overrides]],
        check=True,
        capture_output=True,
    )
    case = sphale.Case.from_toml(SHOCK_TUBE, overrides={**COARSE, "time.end": 0.01, "time.output_interval": 0.005})
    sim = sphale.Simulation(case, threads=1)
    path = tmp_path / "py.h5"
    sim.write(path)
    sim.run(callback=lambda s: s.write(path))
    cli, py = sphale.read(cli_out / "shock_tube.h5"), sphale.read(path)
    assert len(cli) == len(py) == 3
    assert np.array_equal(cli.times, py.times) and np.array_equal(cli.steps, py.steps)
    for field in ("x", "v", "rho", "omega", "p", "m", "id"):
        assert np.array_equal(cli[-1][field], py[-1][field]), field
    assert cli.case_toml == py.case_toml


def test_read_gives_fields_case_and_diagnostics(tmp_path):
    sim = sphale.Simulation(sphale.Case.from_dict(BOX))
    path = tmp_path / "run.h5"
    sim.write(path)
    sim.run(callback=lambda s: s.write(path))
    res = sphale.read(path)
    assert len(res) == 6 and res.case.name == "box"
    last = res[-1]
    assert last["x"].shape == (100, 2) and last["time"] == pytest.approx(0.05)
    assert np.array_equal(last["rho"], sim.density)
    diag = res.diagnostics()
    assert diag["momentum"].shape == (6, 2) and len(diag["mass"]) == 6
    with pytest.raises(IndexError):
        res[6]
    with pytest.raises(OSError, match="No such file"):
        sphale.read(tmp_path / "nothing.h5")
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(OSError, match="not a sphale run file"):
        sphale.read(tmp_path / "text.h5")


def test_probe_interpolates_pressure():
    case = sphale.Case.from_dict(BOX, overrides={"fluid.0.density": 1005.0})
    sim = sphale.Simulation(case)
    p = sim.probe([[0.5, 0.5], [0.2, 0.7]])
    assert np.allclose(p, sim.pressure[0], rtol=1e-12)
    open_box = dict(BOX, domain={"min": [0.0, 0.0], "max": [3.0, 3.0]})
    far = sphale.Simulation(sphale.Case.from_dict(open_box)).probe([[2.9, 2.9]])
    assert np.isnan(far[0])


def test_wall_sensor_reads_the_load_of_a_fluid_at_uniform_pressure():
    closed = dict(BOX, domain={"min": [-0.5, -0.5], "max": [1.5, 1.5]},
                  wall=[{"type": "tank", "min": [0.0, 0.0], "max": [1.0, 1.0]}])
    sim = sphale.Simulation(sphale.Case.from_dict(closed, overrides={"fluid.0.density": 1005.0}))
    assert sim.wall_pressure([[0.5, 0.0]])[0] == 0.0  # before the first step: no load yet
    p = sim.pressure[sim.kind == 0][0]
    sim.step(1)
    floor, side = sim.wall_pressure([[0.5, 0.0], [1.0, 0.5]])
    assert floor == pytest.approx(p, rel=1e-2) and side == pytest.approx(p, rel=1e-2)
    assert sim.wall_bounces == 0  # the wall pressure holds the fluid by itself
    with pytest.raises(ValueError, match="radius"):
        sim.wall_pressure([[0.5, 0.0]], radius=0.0)


def test_instability_raises_and_keeps_the_last_good_state():
    # Half the box sliding at five times the sound speed, forward Euler at a Courant number
    # of 1: the first steps drain particles faster than the lagged positivity limit follows.
    jump = dict(BOX, fluid=[{"min": [0.0, 0.0], "max": [1.0, 1.0], "region": [{"min": [0.0, 0.0], "max": [0.5, 1.0], "density": 1300.0, "velocity": [0.0, 50.0]}]}])
    case = sphale.Case.from_dict(jump, overrides={"time.end": 5.0, "time.output_interval": 0.5, "time.cfl": 1.0, "time.integrator": "euler"})
    sim = sphale.Simulation(case)
    with pytest.raises(sphale.InstabilityError, match="went unstable at step"):
        sim.run()
    assert np.isfinite(sim.density).all() and (sim.density > 0).all()
    assert 0 < sim.time < 5.0


def test_ctrl_c_interrupts_a_long_run_cleanly():
    case = sphale.Case.from_toml(SHOCK_TUBE, overrides={**COARSE, "time.end": 100.0})
    sim = sphale.Simulation(case)
    # A shell starts a background job with SIGINT ignored, and Python then installs no handler
    # for it: the interrupt would be lost and the run go on to t = 100. Python's own handler,
    # for this test only.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run()
    finally:
        timer.join()
        signal.signal(signal.SIGINT, previous)
    t = sim.time
    assert 0 < t < 100.0
    assert np.isfinite(sim.positions).all() and (sim.density > 0).all()
    sim.step(2)
    assert sim.time > t, "the simulation goes on after the interrupt"


def test_two_fluids_expose_mass_and_volume_fractions(tmp_path):
    """A box of two materials: Y is 1 in the first and 0 in the second, α follows, the fluid
    masses hold over steps, and the output file carries both fields; one fluid gives None."""
    spec = dict(BOX)
    spec.pop("eos")
    spec["material"] = [
        {"name": "heavy", "eos": {"type": "tait", "rho0": 1000.0, "c0": 10.0}},
        {"name": "light", "eos": {"type": "linear", "rho0": 1.0, "c0": 20.0}},
    ]
    spec["fluid"] = [{
        "min": [0.0, 0.0], "max": [1.0, 1.0], "material": "heavy",
        "region": [{"min": [0.0, 0.5], "max": [1.0, 1.0], "material": "light"}],
    }]
    sim = sphale.Simulation(sphale.Case.from_dict(spec), threads=1)
    y, alpha = sim.mass_fraction, sim.volume_fraction
    upper = sim.positions[:, 1] > 0.5
    assert np.array_equal(y, np.where(upper, 0.0, 1.0))
    assert np.array_equal(alpha, y)
    heavy = np.sum(sim.mass * y)
    sim.step(5)
    assert abs(np.sum(sim.mass * sim.mass_fraction) - heavy) <= 1e-12 * heavy
    assert ((sim.mass_fraction >= 0.0) & (sim.mass_fraction <= 1.0)).all()
    sim.write(tmp_path / "two.h5")
    frame = sphale.read(tmp_path / "two.h5")[-1]
    assert np.array_equal(frame["y"], sim.mass_fraction)
    assert np.allclose(frame["alpha"], sim.volume_fraction)
    assert "first_fluid_mass" in sphale.read(tmp_path / "two.h5").diagnostics()
    one = sphale.Simulation(sphale.Case.from_dict(BOX), threads=1)
    assert one.mass_fraction is None and one.volume_fraction is None


def test_write_appends_and_never_mixes_cases(tmp_path):
    path = tmp_path / "run.h5"
    first = sphale.Simulation(sphale.Case.from_dict(BOX))
    first.write(path)
    first.step(2)
    first.write(path)
    del first
    gc.collect()
    again = sphale.Simulation(sphale.Case.from_dict(BOX))
    again.step(1)
    again.write(path)  # a new simulation of the same case appends after the two outputs
    del again
    gc.collect()
    res = sphale.read(path)
    assert list(res.steps) == [0, 2, 1] and len(res.diagnostics()["mass"]) == 3
    with pytest.raises(OSError, match="open elsewhere"):
        sphale.Simulation(sphale.Case.from_dict(BOX)).write(path)  # `res` holds it open
    del res
    gc.collect()
    other = sphale.Simulation(sphale.Case.from_dict(BOX, overrides={"resolution.dx": 0.05}))
    with pytest.raises(OSError, match="another case"):
        other.write(path)
    other.write(path, overwrite=True)
    del other
    gc.collect()
    assert len(sphale.read(path)) == 1


def test_run_refuses_an_end_that_is_not_ahead():
    sim = sphale.Simulation(sphale.Case.from_dict(BOX))
    sim.step(1)
    for until in (float("nan"), float("inf"), -1.0, sim.time / 2):
        with pytest.raises(ValueError, match="until"):
            sim.run(until=until)
    for every in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="every"):
            sim.run(until=0.01, every=every)
    # A far end with a fine interval is generated as it is reached, not listed up front.
    calls = []
    assert not sim.run(until=1e4, every=1e-6, callback=lambda s: calls.append(s.time) or len(calls) < 3)
    assert len(calls) == 3


def test_more_threads_than_cores_warn_and_are_capped():
    with pytest.warns(RuntimeWarning, match="cores"):
        sim = sphale.Simulation(sphale.Case.from_dict(BOX), threads=10_000)
    assert sim.threads <= os.cpu_count()


def test_reading_a_file_a_run_is_writing_says_so(tmp_path):
    out = tmp_path / "live"
    run = subprocess.Popen(
        [sphale_binary(), "run", SHOCK_TUBE, "--out", out, "--quiet", "--threads", "1", "--set=time.end=100", "--set=time.output_interval=10",
         *[f"--set={k}={v}".replace(" ", "") for k, v in COARSE.items()]],
        stderr=subprocess.DEVNULL,
    )
    try:
        path = out / "shock_tube.h5"
        for _ in range(400):
            if path.exists():
                break
            threading.Event().wait(0.025)
        threading.Event().wait(0.3)
        with pytest.raises(OSError, match="being written by another program"):
            sphale.read(path)
    finally:
        run.send_signal(signal.SIGINT)
        run.wait(timeout=60)
    assert len(sphale.read(path)) == 2  # the start and the interrupted state


def test_resume_continues_a_run_bit_for_bit(tmp_path):
    jump = dict(BOX, fluid=[{"min": [0.0, 0.0], "max": [1.0, 1.0], "region": [{"min": [0.0, 0.0], "max": [0.5, 1.0], "density": 1010.0}]}])
    whole = sphale.Simulation(sphale.Case.from_dict(jump), threads=2)
    whole.run()
    part_path = tmp_path / "part.h5"
    part = sphale.Simulation(sphale.Case.from_dict(jump, overrides={"time.end": 0.02}), threads=2)
    part.write(part_path)
    part.run(callback=lambda s: s.write(part_path))
    del part
    gc.collect()
    resumed = sphale.Simulation.resume(part_path, threads=2, overrides={"time.end": 0.05})
    assert resumed.time == pytest.approx(0.02) and resumed.steps > 0
    resumed.run(callback=lambda s: s.write(part_path))
    assert resumed.steps == whole.steps
    for field in ("positions", "velocity", "density", "volume"):
        assert np.array_equal(getattr(resumed, field), getattr(whole, field)), field
    del resumed
    gc.collect()
    res = sphale.read(part_path)
    assert len(res) == 6 and res.times[-1] == pytest.approx(0.05)
    assert np.array_equal(res[-1]["rho"], whole.density)
    with pytest.raises(OSError, match="No such file"):
        sphale.Simulation.resume(tmp_path / "none.h5")


def test_a_simulation_busy_in_another_thread_says_so():
    """Calls from a second thread while a run holds the simulation (GIL released) raise a
    RuntimeError that says why, instead of pyo3's "Already mutably borrowed"; the run itself
    goes on undisturbed and the simulation is usable once it returns."""
    case = sphale.Case.from_toml(SHOCK_TUBE, overrides={**COARSE, "time.end": 100.0})
    sim = sphale.Simulation(case, threads=1)
    stop = threading.Event()
    outcome = {}

    def run():
        try:
            outcome["reached"] = sim.run(until=100.0, every=0.05, callback=lambda s: not stop.is_set())
        except BaseException as e:  # noqa: BLE001 - recorded and asserted below
            outcome["error"] = e

    worker = threading.Thread(target=run)
    worker.start()
    busy = []
    try:
        for _ in range(2000):
            for call in (lambda: sim.step(), lambda: sim.time, lambda: sim.density, lambda: sim.run(until=200.0)):
                try:
                    call()
                except RuntimeError as e:
                    busy.append(str(e))
            if len(busy) >= 4:
                break
            threading.Event().wait(0.005)
    finally:
        stop.set()
        worker.join()
    assert busy, "no call found the simulation busy"
    assert all("busy in a call from another thread" in m for m in busy), busy
    assert "error" not in outcome, outcome
    assert outcome["reached"] is False
    t = sim.time
    sim.step(1)
    assert sim.time > t


def test_internal_errors_derive_from_exception():
    # A panic becomes sphale.InternalError, which `except Exception` catches (pyo3's own
    # PanicException derives from BaseException).
    assert issubclass(sphale.InternalError, RuntimeError)


@pytest.mark.parametrize("dimension", [2, 3])
def test_paraview_reads_every_dataset_the_sidecar_names(dimension, tmp_path):
    """The XDMF sidecar of a 2D and of a 3D run references only datasets that exist, with the
    declared shapes and types (scripts/check_xdmf.py reads each); the 3D plot script runs on it."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from check_xdmf import check

    if dimension == 2:
        case, extra = SHOCK_TUBE, [f"--set={k}={v}".replace(" ", "") for k, v in COARSE.items()]
        extra += ["--set=time.end=0.01", "--set=time.output_interval=0.005"]
    else:
        case = ROOT / "cases" / "dam_break_3d_obstacle.toml"
        extra = ["--set=resolution.dx=0.11", "--set=time.end=0.03", "--set=time.output_interval=0.01"]
    subprocess.run([sphale_binary(), "run", case, "--out", tmp_path, "--threads", "1", "--quiet", *extra],
                   check=True, capture_output=True)
    xdmf = next(tmp_path.glob("*.xdmf"))
    assert check(xdmf) == []
    # A sidecar that names a dataset the file lacks is caught.
    broken = tmp_path / "broken.xdmf"
    broken.write_text(xdmf.read_text().replace("/output/000001/rho", "/output/000001/nothing"))
    assert any("has no /output/000001/nothing" in p for p in check(broken))
    if dimension == 3:
        plots = tmp_path / "plots"
        subprocess.run([sys.executable, ROOT / "scripts" / "plot_dam_break_3d.py", tmp_path, "--out", plots],
                       check=True, capture_output=True)
        assert {"heights.png", "pressures.png", "sections.png", "plan.png", "measures.md"} <= {
            p.name for p in plots.iterdir()}
