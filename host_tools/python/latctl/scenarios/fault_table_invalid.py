"""Invalid table at start: latctld is given a copy of the gain table with one byte flipped
(CRC mismatch). It must never steer: latctld refuses to start with exit status 2 and one
line naming the table (cli.h), or, if it runs, never sends ACTIVE=1 and reports TABLE_INVALID."""
from .base import FAULT_SPEED_M_S, TABLE_INVALID, Criteria, Scenario, constant, fault_course

SCENARIO = Scenario(
    name="fault-table-invalid",
    description="latctld started on a gain table with a corrupted byte",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=2.0,
    daemon_table="corrupt",
    expect_no_engage_bits=TABLE_INVALID,
    refusal_exit_status=2,
    criteria=Criteria(must_engage=False, settle_max_abs_e_d_m=None, allowed_faults=TABLE_INVALID),
    offline_ok=False,
)
