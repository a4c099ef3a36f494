"""latctl-emu: the vehicle emulator on its own, against a latctld you started yourself."""
from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import replace
from pathlib import Path

from .. import vehicle
from ..paths import read_csv
from .actuator import ActuatorParams
from .bicycle import BicycleParams, BicycleState
from .canio import VehicleBus, repo_root
from .drive import COLUMNS, CanController, run_lockstep, run_realtime
from .plant import Plant, PlantConfig
from .sensors import SensorNoise

EPILOG = """\
examples (inside build/bin/vcan-run, or on a machine with vcan0 up):
  latctl-traj gen iso-dlc -o dlc.csv && latctl-traj publish --shm /latctl_traj dlc.csv --hold &
  latctld --trigger frame --trace run-trace.csv &
  latctl-emu --start-on dlc.csv --speed 16.7 --duration 9 --lockstep --out run.csv
  latctl-emu --start 0,0.5,0 --speed 10 --duration 20        real time, 100 Hz
The emulated car starts at rest on its pose with the given speed; STEERING_CMD with ACTIVE=1
drives its actuator (delay, lag, rate and angle limits). --out writes one row per cycle.
"""


def _triple(text: str) -> tuple[float, float, float]:
    try:
        x, y, h = (float(v) for v in text.split(","))
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"expected X,Y,HEADING (m, m, rad): {text!r}") from e
    return x, y, h


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="latctl-emu", description=__doc__, epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    start = p.add_mutually_exclusive_group(required=True)
    start.add_argument("--start", type=_triple, help="start pose X,Y,HEADING in the map frame")
    start.add_argument("--start-on", type=Path, help="start on the first point of this CSV path")
    p.add_argument("--speed", type=float, required=True, help="constant speed, m/s")
    p.add_argument("--duration", type=float, default=10.0, help="seconds to drive (10)")
    p.add_argument("--lockstep", action="store_true",
                   help="wait for each STEERING_CMD (latctld --trigger frame)")
    p.add_argument("--can", default="vcan0")
    p.add_argument("--vehicle", type=Path, default=repo_root() / "tables" / "sedan.toml",
                   help="vehicle file of the emulated car (tables/sedan.toml)")
    p.add_argument("--delay-ms", type=float,
                   help="EPS transport delay (default: the vehicle file's actuator_delay)")
    p.add_argument("--lag-ms", type=float, help="EPS time constant (default: actuator_lag)")
    p.add_argument("--rate", type=float, help="EPS rate limit, rad/s (default: max_steer_rate)")
    p.add_argument("--noise", action="store_true", help="typical sensor noise")
    p.add_argument("--out", type=Path, help="CSV of every cycle")
    a = p.parse_args(argv)
    if a.start_on is not None:
        path = read_csv(a.start_on)
        x, y, h = float(path.x[0]), float(path.y[0]), float(path.theta[0])
    else:
        x, y, h = a.start
    act = ActuatorParams.from_vehicle(vehicle.load(a.vehicle))
    act = replace(act, **{k: v for k, v in (
        ("delay_s", None if a.delay_ms is None else a.delay_ms / 1000.0),
        ("lag_s", None if a.lag_ms is None else a.lag_ms / 1000.0),
        ("max_rate_rad_s", a.rate)) if v is not None})
    cfg = PlantConfig(vehicle=BicycleParams.from_vehicle_file(a.vehicle), actuator=act,
                      noise=SensorNoise.typical() if a.noise else SensorNoise())
    plant = Plant(cfg, BicycleState(x_m=x, y_m=y, phi_rad=h), lambda t: a.speed)
    try:
        bus = VehicleBus(a.can)
    except OSError as e:
        print(f"latctl-emu: {a.can}: {e}", file=sys.stderr)
        return 3
    with bus:
        if a.lockstep:
            rec = run_lockstep(plant, CanController(bus), a.duration)
        else:
            rec = run_realtime(plant, bus, a.duration)
    rows = rec.rows
    answered = sum(1 for r in rows if r[COLUMNS.index("answered")] > 0.5)
    active = sum(1 for r in rows if r[COLUMNS.index("active")] > 0.5)
    last = rows[-1] if rows else None
    print(f"latctl-emu: {len(rows)} cycles, {answered} answered, {active} ACTIVE"
          + (f"; end pose {last[1]:.3f}, {last[2]:.3f}, {math.degrees(last[3]):.2f} deg"
             if last else ""))
    if a.out is not None:
        with a.out.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            w.writerows([[f"{v:.9g}" for v in r] for r in rows])
    return 0


if __name__ == "__main__":
    sys.exit(main())
