"""HIL scenarios: one module per scenario (SCENARIO = Scenario(...)), a runner that drives the
real latctld over vcan (or the in-process reference controller offline), metrics, plots.
`latctl-scenario list` shows them; see base.py to add one."""
