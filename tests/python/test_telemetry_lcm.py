"""The telemetry publisher's LCM output, decoded by the PyPI lcm package's own generated types.

The C side (tests/unit/telemetry/telemetry_writer.c) pushes records through the same SPSC ring
and worker thread latctld uses, into LCM's file:// provider (no network). Python reads the log
with lcm.EventLog and checks every record arrived once, in order, with its fields intact.
"""
import subprocess
from pathlib import Path

import lcm
import pytest

from latctl.lcmtypes.latctl_lcm import cycle_t, traj_event_t

ROOT = Path(__file__).resolve().parents[2]
WRITER = ROOT / "build" / "tests" / "telemetry_writer"


@pytest.mark.parametrize("n", [1, 1000, 5000])
def test_every_record_arrives_in_order_with_its_fields(tmp_path, n):
    log = tmp_path / "t.lcmlog"
    out = subprocess.run([str(WRITER), f"file://{log}?mode=w", str(n)],
                         capture_output=True, text=True, check=True)
    assert int(out.stdout) == n
    cycles, events = [], []
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel == "LATCTL_CYCLE":
            cycles.append(cycle_t.decode(ev.data))
        elif ev.channel == "LATCTL_TRAJ":
            events.append(traj_event_t.decode(ev.data))
    assert [c.cycle for c in cycles] == list(range(n))
    for c in cycles[:: max(1, n // 50)]:
        i = c.cycle
        assert c.utime == 1000 * i
        assert c.state == i % 4 and c.faults == i % 17 and c.active == (i % 2 == 0)
        assert c.delta_rad == pytest.approx(i * 1e-3, rel=1e-6, abs=1e-9)
        assert c.e == pytest.approx([i + j / 10 for j in range(4)], rel=1e-6)
        assert c.k == pytest.approx([-1.0, -2.0, -3.0, -4.0])
        assert c.match_index == 3 * i
        assert c.x_m == pytest.approx(500000.0 + i * 0.001, abs=1e-9)
    assert len(events) == 1
    assert (events[0].seq, events[0].count, events[0].kind) == (42, 100, traj_event_t.REJECTED)
    assert events[0].reason == "count 1 < 2"


def test_a_bad_provider_is_a_clear_error():
    out = subprocess.run([str(WRITER), "nosuch://x", "1"], capture_output=True, text=True)
    assert out.returncode == 2
    assert "LCM could not open provider 'nosuch://x'" in out.stderr


def test_the_types_are_the_ones_generated_under_build():
    """Generated files live only under build/ (issue 13): the package imported is lcm-gen's
    output in build/gen/lcm/python, nothing generated sits in the source package."""
    import latctl.lcmtypes
    import latctl.lcmtypes.latctl_lcm as generated

    assert Path(generated.__file__).parent == ROOT / "build" / "gen" / "lcm" / "python" / \
        "latctl_lcm"
    source_pkg = Path(latctl.lcmtypes.__file__).parent
    assert sorted(p.name for p in source_pkg.iterdir() if p.name != "__pycache__") == \
        ["__init__.py"]
