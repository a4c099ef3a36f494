"""The robustness sweep (latctl.scenarios.sweep) and what it stands on: random draws, vehicle
files made from them, divergence as a result, the in-process C cycle, dask.

The sample sweep is the gate `make test` runs: SAMPLE_DRAWS random vehicles + EPSs, each with
the table latctl-table gen makes for it, every sweep scenario nominal and with the model
mismatch, through latctld's own C cycle — no refused table, no error, and no diverged run but
those of oversteering cars at or above 0.8× their critical speed (the open limit in README:
there the safety envelope's kinematic bound and the rate limit, not the table, decide).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import distributed
import numpy as np

from latctl import vehicle
from latctl.emulator.canio import FrameCodec
from latctl.emulator.plant import Mismatch
from latctl.emulator.sensors import Measurement
from latctl.scenarios import registry, runner, sweep, vehicles
from latctl.scenarios.diverge import DivergenceWatch

REPO = Path(__file__).resolve().parents[2]
SEDAN = REPO / "tables" / "sedan.toml"
SEDAN_TABLE = REPO / "build" / "tables" / "sedan.bin"
SAMPLE_DRAWS = 16
SAMPLE_SEED = 11  # not the `make sweep` seed (1): the gate sees other cars than the long sweep


def test_draws_are_reproducible_and_within_the_ranges() -> None:
    a = sweep.draws(40, seed=3)
    b = sweep.draws(7, seed=3)
    assert [d.params for d in a[:7]] == [d.params for d in b]  # draw i does not depend on N
    assert sweep.draws(5, seed=4)[0].params != a[0].params
    for k, (lo, hi) in sweep.RANGES.items():
        v = np.array([d.params[k] for d in a])
        assert lo <= v.min() and v.max() <= hi, k
        assert v.max() - v.min() > 0.5 * (hi - lo), f"{k}: draws do not spread over the range"


def test_a_drawn_vehicle_file_reads_back_with_the_drawn_values(tmp_path: Path) -> None:
    d = sweep.draws(1, seed=5)[0]
    vf = vehicle.load(vehicles.write_variant(SEDAN, tmp_path / "car.toml", d.vehicle_values()))
    base = vehicle.load(SEDAN)
    f32 = lambda x: float(np.float32(x))  # noqa: E731 — the file is read as float32
    ch = vf.chassis
    assert (ch.m, ch.iz, ch.a, ch.b, ch.cf, ch.cr) == tuple(
        f32(v) for v in (d.params["m"], d.params["iz"], d.params["a"], d.params["b"],
                         -d.params["cf_abs"], -d.params["cr_abs"]))
    assert vf.actuator_delay == f32(d.params["actuator_delay"])
    assert vf.actuator_lag == f32(d.params["actuator_lag"])
    assert vf.max_steer_rate == f32(d.params["max_steer_rate"])
    # everything else is the base file's: weights, method, limits, integration figures
    assert (vf.method, vf.ts, vf.max_steer, vf.engage_speed) == \
        (base.method, base.ts, base.max_steer, base.engage_speed)


def test_the_track_overlay_on_the_sedan_is_the_track_profile(tmp_path: Path) -> None:
    """The track profile's overlay (its keys that differ from sedan.toml) applied to sedan.toml
    gives tables/sedan-track.toml key for key; no table key is in it."""
    import tomllib
    track = REPO / "tables" / "sedan-track.toml"
    overlay = vehicles.profile_overlay(track)
    assert overlay and not overlay.keys() & vehicles.TABLE_KEYS
    assert {"max_lat_accel", "max_lat_jerk"} <= overlay.keys()
    made = vehicles.apply_profile(SEDAN, track, tmp_path)
    assert tomllib.loads(made.read_text()) == tomllib.loads(track.read_text())
    assert vehicle.load(made) == vehicle.load(track)
    assert vehicles.apply_profile(SEDAN, track, tmp_path) == made  # named by its content


def test_a_profile_changing_a_table_key_is_refused(tmp_path: Path) -> None:
    for key, value in (("actuator_lag", 0.2), ("r", [0.1, 0.1, 0.3]), ("m", 1500.0)):
        bad = vehicles.write_variant(REPO / "tables" / "sedan-track.toml",
                                     tmp_path / f"bad-{key}.toml", {key: value})
        try:
            vehicles.profile_overlay(bad)
        except vehicles.ProfileError as e:
            assert key in str(e)
        else:
            raise AssertionError(f"a profile changing {key} was accepted")


def test_a_drawn_car_keeps_its_file_and_table_under_the_track_profile(tmp_path: Path) -> None:
    """scenario_options on a track-profile scenario: the controller's file is the drawn car's
    with the profile's envelope (its chassis, EPS and weights, so its own table matches it);
    the emulated car is the drawn file itself."""
    d = sweep.draws(1, seed=SAMPLE_SEED)[0]
    vf = vehicles.write_variant(SEDAN, tmp_path / "car.toml", d.vehicle_values())
    sc = registry.get("highway-dlc-100")
    assert sc.vehicle is not None
    opts = runner.scenario_options(sc, runner.RunOptions(vehicle=vf, table=tmp_path / "t.bin"))
    assert opts.plant_vehicle == vf and opts.table == tmp_path / "t.bin"
    ctl, car = vehicle.load(opts.vehicle), vehicle.load(vf)
    track = vehicle.load(REPO / "tables" / "sedan-track.toml")
    assert (ctl.chassis, ctl.actuator_delay, ctl.actuator_lag, ctl.max_steer_rate,
            ctl.r_rows) == (car.chassis, car.actuator_delay, car.actuator_lag,
                            car.max_steer_rate, car.r_rows)
    assert (ctl.max_lat_accel, ctl.max_lat_jerk, ctl.engage_max_lat_error) == \
        (track.max_lat_accel, track.max_lat_jerk, track.engage_max_lat_error)
    street = registry.get("highway-lc-iso-100")  # no profile: the run's file as is
    assert runner.scenario_options(street, runner.RunOptions(vehicle=vf)).vehicle == vf


def test_the_watch_names_what_diverged() -> None:
    from latctl import paths
    from latctl.emulator.bicycle import BicycleState
    from latctl.emulator.plant import Plant, PlantConfig

    path = paths.straight(100.0)
    watch = DivergenceWatch(path, FrameCodec())
    plant = Plant(PlantConfig(), BicycleState(x_m=10.0, y_m=4.9), lambda t: 10.0)
    ok = Measurement(10.0, 4.9, 0.0, 10.0, 0.0, 2.49)
    assert watch(plant, ok) is None
    assert watch(plant, Measurement(10.0, 4.9, 0.0, 10.0, 0.0, 2.51)) == \
        "diverged: YAW_RATE = 2.51 outside its DBC range [-2.5, 2.5]"
    plant.state.y_m = -5.2
    assert watch(plant, ok) == "diverged: |e_d| = 5.20 m > 5 m"


def test_a_spinning_car_is_a_failed_run_not_a_traceback(tmp_path: Path) -> None:
    """An EPS 0.5 s late at 30 m/s: no controller holds that car. The run stops at the
    divergence, fails with the reason, and its JSON says so."""
    sc = registry.get("straight-offset-30")
    res = runner.run_offline(sc, runner.RunOptions(table=SEDAN_TABLE, mode="offline",
                                                   actuator_overrides={"delay_s": 0.5}))
    assert res.failures[0].startswith("diverged: "), res.failures
    assert res.notes["diverged"] == res.failures[0]
    assert len(res.rec["t"]) < sc.duration_s * 100  # stopped early
    doc = json.loads(runner.write_outputs(res, tmp_path, plot=False)["json"].read_text())
    assert doc["diverged"].startswith("diverged: ") and not doc["passed"]


def test_the_c_cycle_matches_the_float64_reference_on_the_sedan() -> None:
    """The in-process C cycle (float32, CAN frames both ways) and the float64 reference, same
    car, same scenario: the driven lines agree to well under a millimetre of the error budget."""
    sc = registry.get("highway-dlc-100")
    c = runner.run_offline(sc, runner.RunOptions(table=SEDAN_TABLE, mode="offline"))
    ref = runner.run_offline(sc, runner.RunOptions(table=SEDAN_TABLE, mode="reference"))
    assert c.passed and ref.passed, c.failures + ref.failures
    assert abs(c.figures.max_abs_e_d_m - ref.figures.max_abs_e_d_m) < 1e-3
    assert float(np.max(np.abs(c.e_d - ref.e_d))) < 2e-3


def test_mismatch_changes_the_plant_only() -> None:
    opts = runner.RunOptions(mismatch=sweep.MISMATCH)
    nominal = runner.plant_config(runner.RunOptions())
    cfg = runner.plant_config(opts)
    assert math.isclose(cfg.vehicle.m_kg, 1.2 * nominal.vehicle.m_kg)
    assert math.isclose(cfg.vehicle.iz_kg_m2, 1.2 * nominal.vehicle.iz_kg_m2)
    assert math.isclose(cfg.actuator.delay_s, nominal.actuator.delay_s + 0.030)
    assert cfg.vehicle.cf_n_rad == nominal.vehicle.cf_n_rad
    sedan = vehicle.load(SEDAN)
    assert nominal.actuator.delay_s == sedan.actuator_delay  # the EPS is the file's
    assert nominal.actuator.lag_s == sedan.actuator_lag
    assert nominal.actuator.max_rate_rad_s == sedan.max_steer_rate
    assert Mismatch() == runner.RunOptions().mismatch


def test_dask_local_cluster_gives_the_same_figures_as_in_process(tmp_path: Path) -> None:
    cfg = sweep.SweepConfig(scenarios=("straight-offset-30",), cases=("mismatch",),
                            work_dir=tmp_path / "dask")
    todo = sweep.draws(2, seed=SAMPLE_SEED)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        on_dask = sweep.execute(todo, cfg, dask_address=cluster.scheduler_address)
    here = sweep.execute(todo, sweep.SweepConfig(scenarios=cfg.scenarios, cases=cfg.cases,
                                                 work_dir=tmp_path / "here"))
    strip = lambda rs: [{k: v for k, v in r.items() if k != "gen_s"} for r in rs]  # noqa: E731
    assert strip(on_dask) == strip(here)


def test_sample_sweep_has_no_failed_draw(tmp_path: Path) -> None:
    cfg = sweep.SweepConfig(work_dir=tmp_path)
    results = sweep.execute(sweep.draws(SAMPLE_DRAWS, SAMPLE_SEED), cfg, workers=2)
    doc, path = sweep.report(results, cfg, SAMPLE_SEED, tmp_path)
    print(sweep.summary_text(doc))
    s = doc["summary"]
    assert s["draws"] == SAMPLE_DRAWS
    assert not s["refused_tables"], sweep.summary_text(doc)
    assert not s["errors"], s["errors"]
    # Known limit (README): oversteering cars at or above 0.8× their critical speed may diverge;
    # any other divergence fails the gate.
    assert not s["diverged_below_critical"], sweep.summary_text(doc)
    assert all(d["critical_speed_m_s"] < math.inf for d in s["diverged_runs"])
    assert set(s["worst"]) == set(sweep.SCENARIOS)
    assert sweep.plot(doc, tmp_path / "sweep.png").stat().st_size > 10_000
