"""latctl-traj: generate standard paths, publish a trajectory to shared memory, show it."""

from __future__ import annotations

import argparse
import signal
import sys
import time

import numpy as np

from . import paths, traj_shm

EPILOG = """\
examples:
  latctl-traj gen iso-dlc --speed 15 -o dlc.csv          ISO 3888-1 double lane change
  latctl-traj gen highway-dlc --speed 30 --accel 2 -o hw.csv
  latctl-traj gen circle --radius 80 --origin 500000,200000 -o circle.csv
  latctl-traj publish --shm /latctl_traj dlc.csv          write once and exit
  latctl-traj publish --shm /latctl_traj dlc.csv --hold   keep it fresh (10 Hz) until Ctrl-C
  latctl-traj show --shm /latctl_traj
"""


def _origin(text: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"expected X,Y in metres, got {text!r}") from e
    return x, y


def _generate(args: argparse.Namespace) -> paths.Path2D:
    if args.kind == "straight":
        return paths.straight(args.length, args.ds)
    if args.kind == "circle":
        return paths.circle(args.radius, args.ds, args.turns, left=not args.right)
    if args.kind == "iso-dlc":
        return paths.iso_double_lane_change(args.ds)
    if args.kind == "highway-dlc":
        return paths.highway_double_lane_change(args.speed, args.accel, ds=args.ds)
    return paths.s_curve(args.radius, ds=args.ds)


def cmd_gen(args: argparse.Namespace) -> int:
    p = _generate(args).moved(args.origin[0], args.origin[1], args.heading)
    paths.write_csv(args.output, p)
    print(f"{args.kind}: {len(p)} points, {args.ds} m apart, peak lateral acceleration "
          f"{p.peak_lateral_accel(args.speed):.3f} m/s² at {args.speed} m/s -> {args.output}")
    return 0


def _check(p: paths.Path2D, capacity: int) -> str | None:
    a = p.as_array()
    if not np.all(np.isfinite(a)):
        return "non-finite value"
    if len(p) > capacity:
        return f"{len(p)} points exceed the capacity {capacity}"
    if np.any(np.hypot(np.diff(p.x), np.diff(p.y)) == 0):
        return "zero-length segment (repeated point)"
    return None


def cmd_publish(args: argparse.Namespace) -> int:
    try:
        p = paths.read_csv(args.csv)
    except (OSError, ValueError) as e:
        print(f"latctl-traj: {e}", file=sys.stderr)
        return 1
    try:
        w = traj_shm.TrajShmWriter(args.shm, capacity=max(args.capacity, len(p)))
    except traj_shm.TrajShmError as e:
        print(f"latctl-traj: {e}", file=sys.stderr)
        return 1
    with w:
        problem = _check(p, w.capacity)
        if problem:
            print(f"latctl-traj: {args.csv}: {problem}", file=sys.stderr)
            return 1
        seq = w.publish(p.as_array())
        print(f"published {len(p)} points to {args.shm} (seq {seq})")
        if not args.hold:
            return 0
        stop = []
        signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
        try:
            while not stop:
                time.sleep(1.0 / args.rate)
                w.touch()
        except KeyboardInterrupt:
            pass
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    try:
        with traj_shm.TrajShmReader(args.shm) as r:
            s = r.snapshot()
    except traj_shm.TrajShmError as e:
        print(f"latctl-traj: {e}", file=sys.stderr)
        return 1
    age = (time.clock_gettime_ns(time.CLOCK_MONOTONIC) - s.publish_time_ns) / 1e9
    print(f"{args.shm}: capacity {r.capacity}, seq {s.seq}, {s.count} points, "
          f"origin ({s.origin_x_mm / 1000:.3f}, {s.origin_y_mm / 1000:.3f}) m, age {age:.3f} s")
    pts = s.map_points()
    if len(pts):
        print(",".join(paths.CSV_HEADER))
        rows = pts if len(pts) <= 2 * args.head else np.vstack([pts[:args.head], pts[-args.head:]])
        for i, row in enumerate(rows):
            if i == args.head and len(pts) > 2 * args.head:
                print(f"... {len(pts) - 2 * args.head} more")
            print(",".join(f"{v:.6f}" for v in row))
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="latctl-traj", description=__doc__, epilog=EPILOG,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    g = sub.add_parser("gen", help="write a standard path as x,y,theta,kappa CSV",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    g.add_argument("kind", choices=paths.KINDS)
    g.add_argument("-o", "--output", required=True, help="CSV file to write")
    g.add_argument("--speed", type=float, default=15.0,
                   help="m/s: peak lateral acceleration is reported at it (default 15); "
                        "highway-dlc also sizes its transitions for it")
    g.add_argument("--accel", type=float, default=2.0,
                   help="highway-dlc peak lateral acceleration, m/s² (default 2)")
    g.add_argument("--radius", type=float, default=50.0,
                   help="circle radius / s-curve minimum radius, m (default 50)")
    g.add_argument("--turns", type=float, default=1.0, help="circle: turns (default 1)")
    g.add_argument("--right", action="store_true", help="circle: turn right")
    g.add_argument("--length", type=float, default=200.0, help="straight: length, m")
    g.add_argument("--ds", type=float, default=0.5, help="point spacing along the path, m")
    g.add_argument("--origin", type=_origin, default=(0.0, 0.0),
                   help="X,Y map position of the start, m (default 0,0)")
    g.add_argument("--heading", type=float, default=0.0, help="start heading, rad")
    g.set_defaults(func=cmd_gen)

    p = sub.add_parser("publish", help="write a trajectory CSV into the shm object",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", help="trajectory CSV (x,y,theta,kappa; map frame)")
    p.add_argument("--shm", default=traj_shm.DEFAULT_NAME, help="shm name (default %(default)s)")
    p.add_argument("--hold", action="store_true",
                   help="stay running and republish (new publish time) until Ctrl-C/SIGTERM")
    p.add_argument("--rate", type=float, default=10.0, help="--hold republish rate, Hz")
    p.add_argument("--capacity", type=int, default=traj_shm.DEFAULT_CAPACITY,
                   help="points to make room for when creating the object")
    p.set_defaults(func=cmd_publish)

    s = sub.add_parser("show", help="print the shm object's header and first/last points")
    s.add_argument("--shm", default=traj_shm.DEFAULT_NAME, help="shm name (default %(default)s)")
    s.add_argument("--head", type=int, default=3, help="points shown at each end")
    s.set_defaults(func=cmd_show)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
