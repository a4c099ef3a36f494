"""Every scenario of this package: each module defining SCENARIO is one."""
from __future__ import annotations

import importlib
import pkgutil

from .base import Scenario

_NOT_SCENARIOS = {"base", "registry", "cli", "runner", "metrics", "plot", "report",
                  "faultcheck", "trajfaults", "diverge", "vehicles", "sweep", "sweep_draws"}


def all_scenarios() -> dict[str, Scenario]:
    from .. import scenarios as pkg
    found: dict[str, Scenario] = {}
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda i: i.name):
        if info.name in _NOT_SCENARIOS:
            continue
        mod = importlib.import_module(f"{pkg.__name__}.{info.name}")
        sc = getattr(mod, "SCENARIO", None)
        if isinstance(sc, Scenario):
            found[sc.name] = sc
    return found


def get(name: str) -> Scenario:
    scs = all_scenarios()
    if name not in scs:
        raise KeyError(f"no scenario {name!r}; `latctl-scenario list` shows them")
    return scs[name]
