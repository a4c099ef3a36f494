"""Inside the vcan VM: record lock-step scenarios through the real latctld for the MCU replays
(tests/mcu/test_mcu_replay.py).

For each scenario named on the command line, the harness's runner drives latctld (frame
trigger) and records the bus (NAME.can.log, candump format); this script adds NAME.path.csv, the
published trajectory at full double precision (as tests/hil/replay_session.py does),
NAME.vehicle.toml, a copy of the vehicle file latctld ran with (a scenario's profile is an
overlay written to a temporary file), and manifest.json: per scenario that copy, whether the run
passed.

    vcan-run -- .venv/bin/python tests/mcu/record_session.py OUT_DIR NAME...
"""
import json
import os
import shutil
import sys
from pathlib import Path

from latctl import paths
from latctl.scenarios import registry, runner


def main() -> int:
    out = Path(sys.argv[1]).resolve()
    out.mkdir(parents=True, exist_ok=True)
    manifest = {}
    for name in sys.argv[2:]:
        sc = registry.get(name)
        path, _ = runner.prepare(sc)
        with (out / f"{name}.path.csv").open("w") as f:
            f.write(",".join(paths.CSV_HEADER) + "\n")
            for row in path.as_array():
                f.write(",".join(repr(float(v)) for v in row) + "\n")
        opts = runner.scenario_options(sc, runner.RunOptions(mode="lockstep"))
        res = runner.run_can(sc, runner.RunOptions(mode="lockstep"), out)
        vehicle_copy = out / f"{name}.vehicle.toml"
        shutil.copyfile(opts.vehicle, vehicle_copy)
        manifest[name] = {"vehicle": str(vehicle_copy), "passed": res.passed,
                          "failures": res.failures}
        print(f"{name}: passed={res.passed} failures={res.failures}", flush=True)
    (out / "manifest.json").write_text(json.dumps(manifest, indent=1))
    os.sync()
    return 0


if __name__ == "__main__":
    sys.exit(main())
