"""latctl-plot-table: plot K(v) of a gain table, and its stability certificate, as a PNG.

One panel per error gain k1..k4 and, for a dare-actuator table, one for the actuator-state
gains (k_δ and the command history): the stored grid rows as dots, the table's linear
interpolation as a line (what the controller uses). With --error, a panel shows the
interpolation error against the exact gains (scipy, float64, on a dense set of speeds) relative
to each gain's largest |value| — the figure the table size trades against (tables/README.md).
With --certificate, three panels show the certificate stored per grid row over speed: the
closed-loop spectral radius, the delay margin (ms, with the 50 ms default min_delay_margin)
and the range of the common cornering-stiffness factor within which the loop stays stable.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from . import table_file

EPILOG = """examples:
  latctl-plot-table tables/sedan.bin -o build/sedan-k.png
  latctl-plot-table tables/sedan.bin --error --log-speed -o build/sedan-k-error.png
  latctl-plot-table tables/sedan.bin --certificate -o build/sedan-margins.png
"""

GAIN_NAMES = ("k1 (e_d)", "k2 (e_d_dot)", "k3 (e_phi)", "k4 (e_phi_dot)")
DEFAULT_MIN_DELAY_MARGIN_MS = 50.0


def dense_speeds(table: table_file.Table, per_cell: int) -> np.ndarray:
    """`per_cell` speeds in every grid cell plus v_max (the grid rows included)."""
    parts = []
    for s in table.segments:
        v = s.speeds()
        frac = np.arange(per_cell) / per_cell
        parts.append((v[:-1, None] + frac[None, :] * s.dv).ravel())
    parts.append(np.array([table.v_max]))
    return np.concatenate(parts)


def exact_gain(table: table_file.Table, v: float) -> np.ndarray:
    """scipy's gain for the problem in the table's header at v (its weight schedule at v)."""
    from . import lqr  # scipy: only needed for --error

    q, r = table.weights_at(v)
    return lqr.gain(table.chassis, q, r, v, table.method, table.ts, table.actuator_delay,
                    table.actuator_lag)


def interpolation_error(table: table_file.Table, speeds: np.ndarray) -> np.ndarray:
    """(len(speeds), n_gains) |interpolated − exact| / max|exact| per gain (exact from scipy)."""
    exact = np.array([exact_gain(table, v) for v in speeds])
    interp = np.array([table.gain_at(v) for v in speeds])
    scale = np.max(np.abs(exact), axis=0)
    scale[scale == 0.0] = 1.0
    return np.abs(interp - exact) / scale


def plot(table: table_file.Table, out: Path, with_error: bool, log_speed: bool,
         title: str, with_certificate: bool = False) -> float | None:
    """Write the PNG; returns the max relative interpolation error when with_error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_gain_panels = 5 if table.n_gains > 4 else 4
    n_panels = n_gain_panels + (1 if with_error else 0) + (3 if with_certificate else 0)
    fig, axes = plt.subplots(n_panels, 1, sharex=True, figsize=(8, 2.0 * n_panels))
    grid = table.grid()
    speeds = dense_speeds(table, 20)
    interp = np.array([table.gain_at(v) for v in speeds])
    for i, ax in enumerate(axes[:4]):
        ax.plot(speeds, interp[:, i], lw=1.0, label="interpolated")
        ax.plot(grid, table.rows[:, i], ".", ms=3, label="grid rows")
        ax.set_ylabel(GAIN_NAMES[i])
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    if n_gain_panels == 5:
        ax = axes[4]
        names = ["k_delta"] + [f"k_u[k-{j + 1}]" for j in range(table.n_gains - 5)]
        for i, name in enumerate(names):
            ax.plot(speeds, interp[:, 4 + i], lw=1.0, label=name)
        ax.set_ylabel("actuator gains")
        ax.legend(loc="best", fontsize="x-small", ncol=3)
        ax.grid(True, alpha=0.3)
    worst = None
    panel = n_gain_panels
    if with_error:
        err = interpolation_error(table, speeds)
        worst = float(err.max())
        ax = axes[panel]
        panel += 1
        for i in range(table.n_gains):
            ax.semilogy(speeds, np.maximum(err[:, i], 1e-12), lw=0.8, label=f"k{i + 1}")
        ax.axhline(1e-4, color="k", ls="--", lw=0.8, label="1e-4 bound")
        ax.set_ylabel("|error| / max|k|")
        ax.legend(loc="best", fontsize="x-small", ncol=5)
        ax.grid(True, alpha=0.3)
    if with_certificate:
        plot_certificate(table, grid, axes[panel:panel + 3])
    if log_speed:
        axes[-1].set_xscale("log")
    axes[-1].set_xlabel("v (m/s)")
    rows = len(grid)
    fig.suptitle(f"{title}: {table.method}, {len(table.segments)} segments, {rows} rows, "
                 f"{table.total_bytes} bytes" + (f", max error {worst:.2g}" if worst else ""))
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return worst


def plot_certificate(table: table_file.Table, grid: np.ndarray, axes) -> None:
    """Spectral radius, delay margin and stiffness-factor range per grid row."""
    c = table.certificate
    axes[0].plot(grid, c[:, 0], ".-", ms=3, lw=0.8)
    axes[0].axhline(1.0, color="r", ls="--", lw=0.8, label="unstable")
    axes[0].set_ylabel("spectral radius")
    axes[0].legend(loc="best", fontsize="small")
    axes[1].plot(grid, 1e3 * c[:, 1], ".-", ms=3, lw=0.8)
    axes[1].axhline(DEFAULT_MIN_DELAY_MARGIN_MS, color="r", ls="--", lw=0.8,
                    label="default min_delay_margin")
    axes[1].set_ylabel("delay margin (ms)")
    axes[1].legend(loc="best", fontsize="small")
    axes[2].fill_between(grid, c[:, 2], c[:, 3], alpha=0.3, label="stable")
    axes[2].plot(grid, c[:, 2], lw=0.8)
    axes[2].plot(grid, c[:, 3], lw=0.8)
    axes[2].axhline(1.0, color="k", lw=0.6)
    axes[2].set_yscale("log")
    axes[2].set_ylabel("stiffness factor")
    axes[2].legend(loc="best", fontsize="small")
    for ax in axes:
        ax.grid(True, alpha=0.3)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="latctl-plot-table", description=__doc__, epilog=EPILOG,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table", type=Path, help="gain table file (latctl-table gen output)")
    ap.add_argument("-o", "--output", type=Path, required=True, help="PNG to write")
    ap.add_argument("--error", action="store_true",
                    help="add the interpolation error against scipy's exact gains")
    ap.add_argument("--certificate", action="store_true",
                    help="add the stability certificate: spectral radius, delay margin, "
                         "stiffness-factor range per grid row")
    ap.add_argument("--log-speed", action="store_true", help="logarithmic speed axis")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        table = table_file.load(args.table)
    except (OSError, table_file.TableFormatError) as e:
        print(f"latctl-plot-table: {args.table}: {e}", file=sys.stderr)
        return 2
    worst = plot(table, args.output, args.error, args.log_speed, args.table.name,
                 args.certificate)
    print(f"latctl-plot-table: wrote {args.output}"
          + (f" (max interpolation error {worst:.3g})" if worst is not None else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
