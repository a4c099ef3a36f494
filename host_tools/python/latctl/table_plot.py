"""latctl-plot-table: plot K(v) of a gain table as a PNG.

One panel per gain k1..k4: the stored grid rows as dots, the table's linear interpolation as a
line (what the controller uses). With --error, a fifth panel shows the interpolation error
against the exact gains (scipy, float64, on a dense set of speeds) relative to each gain's
largest |value| — the figure the table size trades against (tables/README.md).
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
"""

GAIN_NAMES = ("k1 (e_d)", "k2 (e_d_dot)", "k3 (e_phi)", "k4 (e_phi_dot)")


def dense_speeds(table: table_file.Table, per_cell: int) -> np.ndarray:
    """`per_cell` speeds in every grid cell plus v_max (the grid rows included)."""
    parts = []
    for s in table.segments:
        v = s.speeds()
        frac = np.arange(per_cell) / per_cell
        parts.append((v[:-1, None] + frac[None, :] * s.dv).ravel())
    parts.append(np.array([table.v_max]))
    return np.concatenate(parts)


def interpolation_error(table: table_file.Table, speeds: np.ndarray) -> np.ndarray:
    """(len(speeds), 4) |interpolated − exact| / max|exact| per gain (exact from scipy)."""
    from . import lqr  # scipy: only needed for --error

    exact = np.array([lqr.gain(table.chassis, table.q, table.r, v, table.method, table.ts)
                      for v in speeds])
    interp = np.array([table.gain_at(v) for v in speeds])
    scale = np.max(np.abs(exact), axis=0)
    scale[scale == 0.0] = 1.0
    return np.abs(interp - exact) / scale


def plot(table: table_file.Table, out: Path, with_error: bool, log_speed: bool,
         title: str) -> float | None:
    """Write the PNG; returns the max relative interpolation error when with_error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_panels = 5 if with_error else 4
    fig, axes = plt.subplots(n_panels, 1, sharex=True, figsize=(8, 2.2 * n_panels))
    grid = table.grid()
    speeds = dense_speeds(table, 20)
    interp = np.array([table.gain_at(v) for v in speeds])
    for i, ax in enumerate(axes[:4]):
        ax.plot(speeds, interp[:, i], lw=1.0, label="interpolated")
        ax.plot(grid, table.rows[:, i], ".", ms=3, label="grid rows")
        ax.set_ylabel(GAIN_NAMES[i])
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    worst = None
    if with_error:
        err = interpolation_error(table, speeds)
        worst = float(err.max())
        ax = axes[4]
        for i in range(4):
            ax.semilogy(speeds, np.maximum(err[:, i], 1e-12), lw=0.8, label=f"k{i + 1}")
        ax.axhline(1e-4, color="k", ls="--", lw=0.8, label="1e-4 bound")
        ax.set_ylabel("|error| / max|k|")
        ax.legend(loc="best", fontsize="small", ncol=5)
        ax.grid(True, alpha=0.3)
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


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="latctl-plot-table", description=__doc__, epilog=EPILOG,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table", type=Path, help="gain table file (latctl-table gen output)")
    ap.add_argument("-o", "--output", type=Path, required=True, help="PNG to write")
    ap.add_argument("--error", action="store_true",
                    help="add the interpolation error against scipy's exact gains")
    ap.add_argument("--log-speed", action="store_true", help="logarithmic speed axis")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        table = table_file.load(args.table)
    except (OSError, table_file.TableFormatError) as e:
        print(f"latctl-plot-table: {args.table}: {e}", file=sys.stderr)
        return 2
    worst = plot(table, args.output, args.error, args.log_speed, args.table.name)
    print(f"latctl-plot-table: wrote {args.output}"
          + (f" (max interpolation error {worst:.3g})" if worst is not None else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
