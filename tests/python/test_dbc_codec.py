"""The CAN matrix and the C CAN layer against cantools, the independent oracle.

- The DBC loads in cantools (strict) and carries what issue 3 and the brief fix: names, IDs,
  DLC 8, Intel byte order, COUNTER (4 bits) and CHECKSUM (byte 7) in every message, 10 ms cycle
  times, comments everywhere, the STATE and FAULTS value tables.
- Inputs: frames built by cantools and sealed by latctl.can_checksum decode in C (codec_cli) to
  the values cantools decodes, at both range ends, zero and random values; values beyond a
  signal's [min|max] are OUT_OF_RANGE naming the signal; broken checksums and lengths are refused.
- Outputs: frames encoded in C decode in cantools to the requested values (rounded to the
  resolution, saturated where documented), byte for byte what cantools encodes, with a COUNTER as
  asked and a CHECKSUM that latctl.can_checksum accepts.
"""

import math
import random

import cantools
import numpy as np
import pytest

from can_codec_cli import DBC, run
from latctl import can_checksum

INPUTS = {"VEHICLE_SPEED": ["VX", "VY"], "YAW_RATE": ["YAW_RATE"], "POSE_XY": ["X", "Y"],
          "POSE_HEADING": ["HEADING"],
          "STEERING_STATUS": ["ROAD_WHEEL_ANGLE", "DRIVER_TORQUE", "EPS_STATE"],
          "ADAS_REQUEST": ["ENGAGE"]}
OUTPUTS = {"STEERING_CMD": ["STEER_ANGLE", "ACTIVE"],
           "LATCTL_STATUS": ["STATE", "FAULTS", "LAT_ERROR", "HEADING_ERROR"],
           "LATCTL_ENGAGE_STATUS": ["INACTIVE_REASON", "ENVELOPE_CLAMP", "ENVELOPE_CLAMP_COUNT",
                                    "ENGAGE_BLEND", "ACTUATOR_RESIDUAL"]}
FAULT_BITS = ["TABLE_INVALID", "SPEED_TIMEOUT", "YAW_RATE_TIMEOUT", "POSE_TIMEOUT",
              "CHECKSUM_ERROR", "COUNTER_ERROR", "RANGE_ERROR", "TRAJ_INVALID", "TRAJ_STALE",
              "NO_TRAJ", "BUS_ERROR", "CYCLE_OVERRUN", "BAD_STATE", "TX_ERROR", "EPS_FAULT",
              "INTEGRATION_TIMEOUT"]
EPS_STATES = {0: "NOT_READY", 1: "READY", 2: "ACTIVE", 3: "TEMP_FAULT", 4: "PERM_FAULT"}
INACTIVE_REASONS = ["NONE", "INIT", "EPS_PERM_FAULT", "EPS_TEMP_FAULT", "ACTUATOR_MISMATCH",
                    "FAULT", "NOT_ENGAGED", "EPS_NOT_READY", "DRIVER_OVERRIDE",
                    "DRIVER_RELEASE", "ENGAGE_HOLD", "BELOW_ENGAGE_SPEED", "ERROR_TOO_LARGE"]


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC), strict=True)


def f32(value: float) -> float:
    return float(np.float32(value))


def raw_bounds(sig) -> tuple[int, int]:
    if sig.is_signed:
        return -(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1
    return 0, (1 << sig.length) - 1


def sealed(msg, values: dict, counter: int, strict: bool = True) -> bytes:
    data = msg.encode(dict(values, COUNTER=counter, CHECKSUM=0), strict=strict)
    return can_checksum.seal(msg.frame_id, data)


# ------------------------------------------------------------------------------ the matrix itself

def test_messages_and_signals_are_exactly_the_issue_names(db):
    names = {m.name: [s.name for s in m.signals] for m in db.messages}
    expected = {n: sigs + ["COUNTER", "CHECKSUM"] for n, sigs in {**INPUTS, **OUTPUTS}.items()}
    assert names == expected


def test_ids_dlc_byte_order_and_nodes(db):
    assert [n.name for n in db.nodes] == ["VEHICLE", "LATCTL"]
    for m in db.messages:
        assert m.length == 8 and not m.is_extended_frame
        assert all(s.byte_order == "little_endian" for s in m.signals)
        if m.name in INPUTS:
            assert 0x100 <= m.frame_id < 0x200 and m.senders == ["VEHICLE"]
        else:
            assert 0x200 <= m.frame_id < 0x300 and m.senders == ["LATCTL"]


def test_counter_and_checksum_in_every_message(db):
    for m in db.messages:
        counter = m.get_signal_by_name("COUNTER")
        checksum = m.get_signal_by_name("CHECKSUM")
        assert (counter.length, counter.is_signed, counter.minimum, counter.maximum) == \
            (4, False, 0, 15)
        # The C layer (can_checksum.h CAN_CHECKSUM_BYTE) and can_checksum.py rely on byte 7.
        assert (checksum.start, checksum.length) == (8 * can_checksum.CHECKSUM_BYTE, 8)
        assert counter.start + counter.length <= checksum.start


def test_cycle_times_comments_and_value_tables(db):
    assert db.dbc.attribute_definitions["GenMsgCycleTime"].default_value == 10
    for m in db.messages:
        assert m.cycle_time == 10
        assert m.comment
        assert all(s.comment for s in m.signals), m.name
    status = db.get_message_by_name("LATCTL_STATUS")
    states = status.get_signal_by_name("STATE").choices
    assert {int(k): str(v) for k, v in states.items()} == \
        {0: "INIT", 1: "READY", 2: "ACTIVE", 3: "FAULT"}
    faults = status.get_signal_by_name("FAULTS")
    assert faults.length == 16
    assert {int(k): str(v) for k, v in faults.choices.items()} == \
        {1 << bit: name for bit, name in enumerate(FAULT_BITS)}
    eps = db.get_message_by_name("STEERING_STATUS").get_signal_by_name("EPS_STATE")
    assert {int(k): str(v) for k, v in eps.choices.items()} == EPS_STATES
    engage = db.get_message_by_name("ADAS_REQUEST").get_signal_by_name("ENGAGE")
    assert (engage.length, engage.minimum, engage.maximum) == (1, 0, 1)
    reason = db.get_message_by_name("LATCTL_ENGAGE_STATUS").get_signal_by_name("INACTIVE_REASON")
    assert {int(k): str(v) for k, v in reason.choices.items()} == dict(enumerate(INACTIVE_REASONS))
    assert (db.get_message_by_name("STEERING_STATUS").frame_id,
            db.get_message_by_name("ADAS_REQUEST").frame_id) == (0x104, 0x105)


def test_ranges_and_resolutions_fit_a_real_car(db):
    def sig(m, s):
        return db.get_message_by_name(m).get_signal_by_name(s)
    # (message, signal, min, max, resolution)
    for m, s, lo, hi, res in [("VEHICLE_SPEED", "VX", -10, 70, 0.01),
                              ("VEHICLE_SPEED", "VY", -20, 20, 0.01),
                              ("YAW_RATE", "YAW_RATE", -2.5, 2.5, 1e-4),
                              ("POSE_XY", "X", -33554.432, 33554.431, 1e-3),
                              ("POSE_XY", "Y", -33554.432, 33554.431, 1e-3),
                              ("POSE_HEADING", "HEADING", -3.1416, 3.1416, 1e-4),
                              ("STEERING_CMD", "STEER_ANGLE", -0.8, 0.8, 1e-4),
                              ("STEERING_STATUS", "ROAD_WHEEL_ANGLE", -0.8, 0.8, 1e-4),
                              ("STEERING_STATUS", "DRIVER_TORQUE", -50, 50, 0.01)]:
        g = sig(m, s)
        assert (g.minimum, g.maximum, g.scale, g.offset) == (lo, hi, res, 0), (m, s)
        raw_lo, raw_hi = raw_bounds(g)
        assert raw_lo * g.scale <= lo and hi <= raw_hi * g.scale, (m, s)
    assert sig("POSE_HEADING", "HEADING").maximum >= math.pi


# ------------------------------------------------------------------------------------------ inputs

def input_cases(db, rng):
    """(message, values) at both ends of every signal, zero, and random values."""
    cases = []
    for name, sigs in INPUTS.items():
        msg = db.get_message_by_name(name)
        limits = [msg.get_signal_by_name(s) for s in sigs]
        for pick in ("minimum", "maximum"):
            cases.append((msg, {g.name: getattr(g, pick) for g in limits}))
        cases.append((msg, {g.name: 0.0 for g in limits}))
        for _ in range(300):
            cases.append((msg, {g.name: rng.uniform(g.minimum, g.maximum) for g in limits}))
    return cases


def test_cantools_encode_then_c_decode(db):
    rng = random.Random(10)
    cases = input_cases(db, rng)
    frames = []
    for msg, values in cases:
        counter = rng.randrange(16)
        frames.append((msg, counter, sealed(msg, values, counter)))
    answers = run([f"decode {m.frame_id:#x} {data.hex()}" for m, _, data in frames])
    for (msg, counter, data), ans in zip(frames, answers):
        assert ans["status"] == "OK", (msg.name, data.hex(), ans)
        assert ans["kind"] == msg.name and int(ans["counter"]) == counter
        oracle = msg.decode(data, decode_choices=False)
        for sig in INPUTS[msg.name]:
            if sig in ("X", "Y"):
                assert int(ans[f"{sig}_MM"]) == round(oracle[sig] * 1000), (sig, data.hex())
            else:
                assert f32(float(ans[sig])) == f32(oracle[sig]), (sig, data.hex(), ans)


def test_values_beyond_the_dbc_range_are_out_of_range_naming_the_signal(db):
    lines, expected = [], []
    for name, sigs in INPUTS.items():
        msg = db.get_message_by_name(name)
        for sig_name in sigs:
            sig = msg.get_signal_by_name(sig_name)
            raw_lo, raw_hi = raw_bounds(sig)
            beyond = []
            if raw_lo < round(sig.minimum / sig.scale):
                beyond += [sig.minimum - sig.scale, raw_lo * sig.scale]
            if raw_hi > round(sig.maximum / sig.scale):
                beyond += [sig.maximum + sig.scale, raw_hi * sig.scale]
            for value in beyond:
                values = {s: 0.0 for s in sigs}
                values[sig_name] = value
                lines.append(f"decode {msg.frame_id:#x} "
                             f"{sealed(msg, values, 0, strict=False).hex()}")
                expected.append(sig_name)
    assert len(expected) >= 13  # VX, VY, YAW_RATE, HEADING, the angle, torque at both ends; EPS_STATE
    assert "EPS_STATE" in expected
    for ans, sig_name in zip(run(lines), expected):
        assert ans["status"] == "OUT_OF_RANGE" and ans["bad"] == sig_name, ans


# Input signals whose DBC range is their whole raw field: no frame can carry a value outside it,
# so the C decoder makes no range check for them (firmware/can/can_frames.c, decode_pose_xy and
# decode_adas_request). A DBC that narrows one of them needs that check back: this test says so.
UNCHECKED_INPUT_SIGNALS = {("POSE_XY", "X"), ("POSE_XY", "Y"), ("ADAS_REQUEST", "ENGAGE")}


def test_only_inputs_that_fill_their_field_go_without_a_range_check(db):
    for name, sigs in INPUTS.items():
        msg = db.get_message_by_name(name)
        for sig_name in sigs:
            sig = msg.get_signal_by_name(sig_name)
            raw_lo, raw_hi = raw_bounds(sig)
            fills_field = (round((sig.minimum - sig.offset) / sig.scale) <= raw_lo
                           and round((sig.maximum - sig.offset) / sig.scale) >= raw_hi)
            assert fills_field == ((name, sig_name) in UNCHECKED_INPUT_SIGNALS), \
                (name, sig_name, "fills its field" if fills_field else "can leave its range")


def test_broken_frames_are_refused(db):
    msg = db.get_message_by_name("YAW_RATE")
    good = sealed(msg, {"YAW_RATE": 0.5}, 3)
    flipped = bytes([good[0] ^ 0x01]) + good[1:]
    wrong_crc = good[:7] + bytes([good[7] ^ 0xFF])
    answers = run([f"decode 0x101 {good.hex()}", f"decode 0x101 {flipped.hex()}",
                   f"decode 0x101 {wrong_crc.hex()}", f"decode 0x101 {good[:7].hex()}",
                   f"decode 0x100 {good.hex()}", f"decode 0x7ff {good.hex()}",
                   f"decode 0x200 {good.hex()}"])
    assert [a["status"] for a in answers] == ["OK", "BAD_CHECKSUM", "BAD_CHECKSUM", "BAD_DLC",
                                             "BAD_CHECKSUM", "UNKNOWN_ID", "UNKNOWN_ID"]


# ----------------------------------------------------------------------------------------- outputs

def check_output_frame(msg, hex_payload: str, counter: int) -> dict:
    data = bytes.fromhex(hex_payload)
    assert can_checksum.checksum_ok(msg.frame_id, data), hex_payload
    decoded = msg.decode(data, decode_choices=False)
    assert decoded["COUNTER"] == counter % 16
    return decoded


def test_c_steering_cmd_then_cantools_decode(db):
    msg = db.get_message_by_name("STEERING_CMD")
    sig = msg.get_signal_by_name("STEER_ANGLE")
    rng = random.Random(11)
    angles = [f32(sig.minimum), f32(sig.maximum), 0.0, f32(-0.8), f32(0.8)] + \
        [f32(rng.uniform(sig.minimum, sig.maximum)) for _ in range(500)]
    cases = [(a, rng.randrange(2), rng.randrange(40)) for a in angles]
    answers = run([f"steer {a!r} {act} {ctr}" for a, act, ctr in cases])
    for (angle, active, counter), ans in zip(cases, answers):
        assert ans["status"] == "OK", (angle, ans)
        decoded = check_output_frame(msg, ans["hex"], counter)
        assert abs(decoded["STEER_ANGLE"] - angle) <= sig.scale / 2 + 1e-12, (angle, decoded)
        assert decoded["ACTIVE"] == active
        # Byte for byte what cantools makes of the same request.
        oracle = sealed(msg, {"STEER_ANGLE": angle, "ACTIVE": active}, counter % 16, strict=False)
        assert ans["hex"] == oracle.hex().upper(), angle


def test_c_steering_cmd_refuses_what_it_cannot_send(db):
    answers = run(["steer 0.80006 1 0", "steer -0.9 1 0", "steer nan 1 0", "steer inf 0 0"])
    assert [a["status"] for a in answers] == ["OUT_OF_RANGE"] * 4


def test_c_latctl_status_then_cantools_decode(db):
    msg = db.get_message_by_name("LATCTL_STATUS")
    lat = msg.get_signal_by_name("LAT_ERROR")
    head = msg.get_signal_by_name("HEADING_ERROR")
    rng = random.Random(12)
    cases = [(0, 0, 0.0, 0.0), (3, 0xFFFF, f32(lat.minimum), f32(head.maximum)),
             (2, 0x3FFF, f32(lat.maximum), f32(head.minimum)),
             (3, 1 << 13, 1e6, -50.0)]  # beyond the range: saturated
    for _ in range(500):
        cases.append((rng.randrange(4), rng.getrandbits(16),
                      f32(rng.uniform(lat.minimum, lat.maximum)),
                      f32(rng.uniform(head.minimum, head.maximum))))
    counters = [rng.randrange(16) for _ in cases]
    answers = run([f"status {s} {fl} {e!r} {h!r} {c}"
                   for (s, fl, e, h), c in zip(cases, counters)])
    for (state, faults, e, h), counter, ans in zip(cases, counters, answers):
        assert ans["status"] == "OK", ans
        decoded = check_output_frame(msg, ans["hex"], counter)
        assert decoded["STATE"] == state and decoded["FAULTS"] == faults
        e_sat = min(max(e, lat.minimum), lat.maximum)
        h_sat = min(max(h, head.minimum), head.maximum)
        assert abs(decoded["LAT_ERROR"] - e_sat) <= lat.scale / 2 + 1e-12, (e, decoded)
        assert abs(decoded["HEADING_ERROR"] - h_sat) <= head.scale / 2 + 1e-12, (h, decoded)
        oracle = sealed(msg, {"STATE": state, "FAULTS": faults, "LAT_ERROR": e_sat,
                              "HEADING_ERROR": h_sat}, counter, strict=False)
        assert ans["hex"] == oracle.hex().upper(), (state, faults, e, h)


def test_c_latctl_status_nan_and_bad_state(db):
    msg = db.get_message_by_name("LATCTL_STATUS")
    answers = run(["status 1 16 nan nan 4", "status 4 0 0 0 0"])
    decoded = check_output_frame(msg, answers[0]["hex"], 4)
    assert decoded["LAT_ERROR"] == 0 and decoded["HEADING_ERROR"] == 0
    assert answers[1]["status"] == "OUT_OF_RANGE"


def test_c_latctl_engage_status_then_cantools_decode(db):
    msg = db.get_message_by_name("LATCTL_ENGAGE_STATUS")
    res = msg.get_signal_by_name("ACTUATOR_RESIDUAL")
    rng = random.Random(13)
    cases = [(0, 0, 0, 0.0, 0.0), (12, 1, 70000, 1.7, -9.0),  # count and values saturated
             (5, 1, 65535, float("nan"), float("nan"))]
    for _ in range(300):
        cases.append((rng.randrange(13), rng.randrange(2), rng.randrange(70000),
                      f32(rng.uniform(-0.2, 1.2)), f32(rng.uniform(-4.0, 4.0))))
    counters = [rng.randrange(16) for _ in cases]
    answers = run([f"engage {r} {c} {n} {b!r} {e!r} {k}"
                   for (r, c, n, b, e), k in zip(cases, counters)] + ["engage 13 0 0 0 0 0"])
    assert answers[-1]["status"] == "OUT_OF_RANGE"
    for (reason, clamp, count, blend, resid), counter, ans in zip(cases, counters, answers):
        assert ans["status"] == "OK", ans
        d = check_output_frame(msg, ans["hex"], counter)
        assert d["INACTIVE_REASON"] == reason and d["ENVELOPE_CLAMP"] == clamp
        assert d["ENVELOPE_CLAMP_COUNT"] == min(count, 65535)
        b_sat = 0.0 if math.isnan(blend) else min(max(blend, 0.0), 1.0)
        r_sat = 0.0 if math.isnan(resid) else min(max(resid, res.minimum), res.maximum)
        assert abs(d["ENGAGE_BLEND"] - b_sat) <= 0.005 + 1e-9, (blend, d)
        assert abs(d["ACTUATOR_RESIDUAL"] - r_sat) <= res.scale / 2 + 1e-12, (resid, d)
