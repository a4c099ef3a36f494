"""CRC-8/SAE-J1850: the Python implementation (latctl.can_checksum) against the catalogue check
value and the crccheck package, and the C implementation (via codec_cli) against Python on
random data, including the frame checksum rule (ID big-endian + payload bytes 0..6)."""

import random

from crccheck.crc import Crc8SaeJ1850

from can_codec_cli import run
from latctl import can_checksum


def test_check_value():
    assert can_checksum.crc8_j1850(b"123456789") == 0x4B == can_checksum.CRC8_CHECK


def test_python_matches_crccheck_on_random_data():
    rng = random.Random(1)
    for _ in range(2000):
        data = bytes(rng.getrandbits(8) for _ in range(rng.randrange(0, 40)))
        assert can_checksum.crc8_j1850(data) == Crc8SaeJ1850.calc(data), data.hex()


def test_c_matches_python_on_random_data():
    rng = random.Random(2)
    buffers = [b"", b"123456789"] + [bytes(rng.getrandbits(8) for _ in range(rng.randrange(1, 64)))
                                     for _ in range(3000)]
    answers = run([f"crc {b.hex() or '-'}" for b in buffers])
    for data, answer in zip(buffers, answers):
        assert int(answer["crc"], 16) == can_checksum.crc8_j1850(data), data.hex()


def test_c_frame_checksum_matches_python():
    rng = random.Random(3)
    frames = [(rng.randrange(0, 0x800), bytes(rng.getrandbits(8) for _ in range(8)))
              for _ in range(3000)]
    answers = run([f"frame_crc {fid:#x} {payload.hex()}" for fid, payload in frames])
    for (fid, payload), answer in zip(frames, answers):
        expected = Crc8SaeJ1850.calc(bytes([fid >> 8, fid & 0xFF]) + payload[:7])
        assert int(answer["crc"], 16) == expected == can_checksum.frame_checksum(fid, payload)


def test_seal_and_checksum_ok():
    payload = can_checksum.seal(0x102, bytes(range(8)))
    assert can_checksum.checksum_ok(0x102, payload)
    assert not can_checksum.checksum_ok(0x103, payload)
    assert payload[:7] == bytes(range(7))


def test_counter_policy_helpers():
    assert [can_checksum.next_counter(c) for c in (0, 14, 15)] == [1, 15, 0]
    assert can_checksum.classify_counter(None, 9) == "FIRST"
    assert can_checksum.classify_counter(15, 0) == "OK"
    assert can_checksum.classify_counter(4, 4) == "REPEAT"
    assert can_checksum.classify_counter(4, 6) == "SKIP"
    assert can_checksum.classify_counter(4, 3) == "LATE"
    assert can_checksum.classify_counter(0, 15) == "LATE"
    assert can_checksum.classify_counter(4, 16) == "INVALID"
    mon = can_checksum.CounterMonitor()
    results = [mon.check(c) for c in (0, 0, 0, 0, 0)]
    assert results == ["FIRST", "REPEAT", "REPEAT", "REPEAT", "REPEAT"] and not mon.faulted
    mon.check(0)
    assert mon.faulted
    for c in range(1, 5):
        mon.check(c)
        assert mon.faulted
    mon.check(5)
    assert not mon.faulted
