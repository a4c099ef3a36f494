"""Write the fuzz targets' seed corpora into tests/fuzz/corpus/ (committed; rerun to refresh).

Seeds are valid inputs made by independent means — frames packed by cantools from the DBC and
sealed by latctl.can_checksum, a trajectory object written by the Python shm writer, the
committed tables and vehicle files — plus a few broken ones, so the fuzzer starts from inputs
that reach deep into each parser.

    .venv/bin/python tests/fuzz/make_seeds.py
"""
import math
import os
import shutil
import struct
from pathlib import Path

import cantools
import numpy as np

from latctl import can_checksum
from latctl.traj_shm import TrajShmWriter, shm_path

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "fuzz" / "corpus"
DB = cantools.database.load_file(str(ROOT / "dbc" / "latctl.dbc"))


def frame_record(name: str, signals: dict, counter: int, dlc: int = 8) -> bytes:
    msg = DB.get_message_by_name(name)
    payload = can_checksum.seal(msg.frame_id, msg.encode({**signals, "COUNTER": counter, "CHECKSUM": 0}))
    return struct.pack("<BBB", msg.frame_id & 0xFF, msg.frame_id >> 8, dlc) + payload


def sample_records(k: int, x: float, y: float, heading: float, vx: float, engage: int = 1,
                   torque: float = 0.0, eps_state: int = 2, wheel: float = 0.0) -> bytes:
    c = k % 16
    return (frame_record("VEHICLE_SPEED", {"VX": vx, "VY": 0.1}, c)
            + frame_record("YAW_RATE", {"YAW_RATE": 0.05}, c)
            + frame_record("STEERING_STATUS", {"ROAD_WHEEL_ANGLE": wheel, "DRIVER_TORQUE": torque,
                                               "EPS_STATE": eps_state}, c)
            + frame_record("ADAS_REQUEST", {"ENGAGE": engage}, c)
            + frame_record("POSE_XY", {"X": x, "Y": y}, c)
            + frame_record("POSE_HEADING", {"HEADING": heading}, c))


def write(target: str, name: str, data: bytes) -> None:
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def can_seeds() -> None:
    drive = b"".join(sample_records(k, 10.0 + 0.15 * k, -3.0, 0.01 * k, 15.0) for k in range(12))
    write("fuzz_can_rx", "drive", drive)
    bad = bytearray(drive)
    bad[3 + 7] ^= 0xFF  # first frame's checksum byte
    write("fuzz_can_rx", "bad_checksum", bytes(bad))
    write("fuzz_can_rx", "repeat_counter", sample_records(3, 1.0, 2.0, 0.5, 3.0) * 3)
    write("fuzz_can_rx", "range_ends", sample_records(0, -33554.432, 33554.431, -3.1416, 70.0))


def app_seeds() -> None:
    """fuzz_app_cycle: a drive along its straight trajectory (x along +x, 0.5 m left, 10 m/s)
    long enough to engage (100 ms hold there), with ENGAGE toggles, a driver grab, EPS faults."""
    def drive(n: int, **kw) -> bytes:
        return b"".join(sample_records(k, 0.1 * k, 0.5, 0.0, 10.0, **kw) for k in range(n))
    write("fuzz_app_cycle", "engage", drive(40))
    write("fuzz_app_cycle", "engage_off", drive(20) + drive(10, engage=0) + drive(10))
    write("fuzz_app_cycle", "grab", drive(20) + drive(20, torque=4.0) + drive(20))
    write("fuzz_app_cycle", "eps_temp", drive(20) + drive(5, eps_state=3) + drive(20))
    write("fuzz_app_cycle", "eps_perm", drive(20) + drive(1, eps_state=4) + drive(10))
    write("fuzz_app_cycle", "stuck_wheel", drive(20) + drive(40, wheel=0.3))
    write("fuzz_app_cycle", "fast", b"".join(sample_records(k, 0.3 * k, 2.5, 0.0, 30.0)
                                             for k in range(60)))


def shm_seeds() -> None:
    name = f"/latctl_fuzz_seed_{os.getpid()}"
    xs = np.linspace(0.0, 60.0, 121)
    straight = np.column_stack([xs + 500000.0, np.full_like(xs, -20.0), np.zeros_like(xs), np.zeros_like(xs)])
    circle_t = np.linspace(0.0, math.pi / 2, 80)
    circle = np.column_stack([50.0 * np.sin(circle_t), 50.0 - 50.0 * np.cos(circle_t), circle_t,
                              np.full_like(circle_t, 1 / 50.0)])
    for label, p in (("straight", straight), ("circle", circle)):
        with TrajShmWriter(name, capacity=len(p) + 8) as w:
            w.publish(p)
            write("fuzz_traj_shm", label, Path(shm_path(name)).read_bytes())
        os.unlink(shm_path(name))


def table_and_vehicle_seeds() -> None:
    (CORPUS / "fuzz_table").mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "tables" / "sedan.bin", CORPUS / "fuzz_table" / "sedan.bin")
    for toml in sorted((ROOT / "tables").glob("*.toml")):
        write("fuzz_vehicle_file", toml.name, toml.read_bytes())
    write("fuzz_vehicle_file", "bad_key.toml", b"a = 1.0\nbogus = 3\n")


def core_seeds() -> None:
    # Record: dx_mm, dy_mm (even = offsets from the path origin), phi, vx, vy, yaw rate, dt.
    rec = struct.Struct("<iifffff")
    drive = b"".join(rec.pack(150 * k * 10, 300, 0.02, 15.0, 0.1, 0.01, 0.01) for k in range(40))
    write("fuzz_core_cycle", "drive", drive)
    write("fuzz_core_cycle", "nonfinite", rec.pack(0, 0, float("nan"), float("inf"), 0.0, 0.0, 0.01))
    write("fuzz_core_cycle", "reverse", rec.pack(2000, 0, 0.0, -2.0, 0.0, 0.0, 0.01) * 3)


if __name__ == "__main__":
    can_seeds()
    app_seeds()
    shm_seeds()
    table_and_vehicle_seeds()
    core_seeds()
    print(f"seeds written under {CORPUS.relative_to(ROOT)}")
