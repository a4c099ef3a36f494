"""The PNG of one run: path vs driven line, e_d, e_φ, δ and δ_f over time."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..paths import Path2D  # noqa: E402


def plot_run(out_png: Path, title: str, path: Path2D, rec: dict[str, np.ndarray],
             e_d: np.ndarray, e_phi: np.ndarray, delta_ff: np.ndarray | None) -> None:
    t = rec["t"]
    fig, ax = plt.subplots(4, 1, figsize=(10, 12), constrained_layout=True)
    ox, oy = float(path.x[0]), float(path.y[0])
    ax[0].plot(path.x - ox, path.y - oy, "k--", lw=1, label="path")
    ax[0].plot(rec["x"] - ox, rec["y"] - oy, "C0", lw=1.2, label="driven (CoG)")
    ax[0].set_xlabel(f"x − {ox:.0f} (m)")
    ax[0].set_ylabel(f"y − {oy:.0f} (m)")
    if np.ptp(path.y) > 0.2 * np.ptp(path.x):  # a lane change is unreadable at equal scales
        ax[0].set_aspect("equal", adjustable="datalim")
    ax[0].legend(loc="best")
    ax[0].set_title(title)
    active = rec["active"] > 0.5
    for a in ax[1:]:
        a.fill_between(t, 0, 1, where=~active, transform=a.get_xaxis_transform(),
                       color="0.9", label="not ACTIVE")
    ax[1].plot(t, e_d, "C0")
    ax[1].set_ylabel("e_d (m)")
    ax[2].plot(t, np.degrees(e_phi), "C1")
    ax[2].set_ylabel("e_φ (deg)")
    ax[3].plot(t, rec["delta_cmd"], "C2", label="δ commanded")
    ax[3].plot(t, rec["delta"], "C3", lw=0.8, label="δ road wheel (actuator)")
    if delta_ff is not None:
        ax[3].plot(t[:len(delta_ff)], delta_ff[:len(t)], "C4--", lw=0.8, label="δ_f")
    ax[3].set_ylabel("δ (rad)")
    ax[3].set_xlabel("t (s)")
    ax[3].legend(loc="best")
    for a in ax[1:]:
        a.grid(True, alpha=0.3)
    fig.savefig(out_png, dpi=90)
    plt.close(fig)
