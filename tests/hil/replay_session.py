"""Inside the vcan VM: record one lock-step scenario for test_replay_telemetry.py.

Runs the ISO 3888-1 lane change through the real latctld with the harness's runner, which
records every run's CAN log (candump format) and latctld's LCM telemetry log (file provider: no
network). Writes into OUT_DIR the runner's files (iso-dlc-60.can.log, iso-dlc-60.lcmlog,
iso-dlc-60.trace.csv, ...) and path.csv, the published trajectory at full double precision.

    vcan-run -- .venv/bin/python tests/hil/replay_session.py OUT_DIR
"""
import os
import sys
from pathlib import Path

from latctl import paths
from latctl.scenarios import registry, runner

SCENARIO = "iso-dlc-60"


def main() -> int:
    out = Path(sys.argv[1]).resolve()
    out.mkdir(parents=True, exist_ok=True)
    sc = registry.get(SCENARIO)
    path, _ = runner.prepare(sc)
    # paths.write_csv keeps 12 digits; the replay must see exactly the float32 points the shm
    # publisher made from these doubles, so every digit goes into the file.
    with (out / "path.csv").open("w") as f:
        f.write(",".join(paths.CSV_HEADER) + "\n")
        for row in path.as_array():
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    res = runner.run_can(sc, runner.RunOptions(mode="lockstep"), out)
    runner.write_outputs(res, out, plot=False)
    print(f"{SCENARIO}: passed={res.passed} failures={res.failures}")
    os.sync()
    return 0 if res.passed else 1


if __name__ == "__main__":
    sys.exit(main())
