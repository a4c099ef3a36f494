"""latctld's LCM telemetry types (platform/linux/telemetry/*.lcm, lcm package latctl_lcm),
imported as latctl.lcmtypes.latctl_lcm (cycle_t, traj_event_t).

lcm-gen writes them at build time into this source tree's build/gen/lcm/python/ (`make`;
mk/48-telemetry.mk: generated files live only under build/); this package's path includes that
folder. Before `make` the import fails: "No module named 'latctl.lcmtypes.latctl_lcm'"."""

from ..tree import repo_root

__path__.insert(0, str(repo_root() / "build" / "gen" / "lcm" / "python"))  # before any stale copy
