"""Inside the vcan VM: record one lock-step scenario for test_replay_telemetry.py.

Runs the ISO 3888-1 lane change through the real latctld (the harness's runner, unchanged) while
python-can's logger records every frame on vcan0 into a candump-format log, and latctld itself
publishes its LCM telemetry into an LCM log file (file:// provider: no network). Writes into
OUT_DIR: can.log, telemetry.lcmlog, path.csv, and the runner's own result files.

    vcan-run -- .venv/bin/python tests/hil/replay_session.py OUT_DIR
"""
import os
import stat
import sys
import time
from pathlib import Path

import can

from latctl import paths
from latctl.scenarios import registry, runner

REPO = Path(__file__).resolve().parents[2]
SCENARIO = "iso-dlc-60"


def latctld_with_telemetry(out: Path) -> Path:
    """A wrapper that starts the real latctld with --lcm added, so the runner stays as it is."""
    wrapper = out / "latctld-lcm"
    wrapper.write_text("#!/bin/sh\n"
                       f"exec '{REPO / 'build' / 'bin' / 'latctld'}' \"$@\" "
                       f"--lcm 'file://{out / 'telemetry.lcmlog'}?mode=w'\n")
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IXUSR)
    return wrapper


def main() -> int:
    out = Path(sys.argv[1]).resolve()
    out.mkdir(parents=True, exist_ok=True)
    sc = registry.get(SCENARIO)
    path, _ = runner.prepare(sc)
    # Full double precision (paths.write_csv keeps 12 digits): the replay must see exactly the
    # float32 points the shm publisher made from these doubles.
    with (out / "path.csv").open("w") as f:
        f.write(",".join(paths.CSV_HEADER) + "\n")
        for row in path.as_array():
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    opts = runner.RunOptions(latctld=latctld_with_telemetry(out), mode="lockstep")
    bus = can.Bus(interface="socketcan", channel="vcan0", receive_own_messages=False)
    logger = can.Logger(str(out / "can.log"))
    notifier = can.Notifier(bus, [logger])
    try:
        res = runner.run_can(sc, opts, out)
        time.sleep(0.2)  # the final ACTIVE=0 frame reaches the logger
    finally:
        notifier.stop()
        logger.stop()
        bus.shutdown()
    runner.write_outputs(res, out, plot=False)
    print(f"{SCENARIO}: passed={res.passed} failures={res.failures}")
    os.sync()
    return 0 if res.passed else 1


if __name__ == "__main__":
    sys.exit(main())
