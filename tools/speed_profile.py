#!/usr/bin/env python3
"""The fastest speed profile along the road a run drove, at a combined acceleration
a_max, against the run's own mean speed (issue: "any SUMO network", SPEC 8.4's target).

    tools/speed_profile.py LOG.csv --a-max A [--min-ratio R]

The road is the one of the run's log.csv: its reference curvature `kappa` and
`speed_limit` at each distance `s` the car passed (the reference is the path smoothed
inside the lane, so this is the profile of the smoothed centre line). The profile is
the point-mass limit on that path: at each point
    v <= speed limit,   v^2 |kappa| <= a_max            (lateral)
and between points, on the friction circle,
    d(v^2)/ds = 2 a_long,   |a_long| <= sqrt(a_max^2 - (v^2 kappa)^2),
solved by the usual forward pass (accelerate from the run's start speed) and backward
pass (brake for what comes), on a grid of GRID_M. The end is free (the route goes on;
the run's own stop at its end is not required). Its mean speed is distance / time.

Prints one line: both mean speeds and their ratio (the run's over the profile's).
With --min-ratio, exits 1 when the ratio is lower. Bad input: one line, exit 2.
Standard library only: tools/figures imports it.
"""

import argparse
import csv
import math
import sys

GRID_M = 0.25  # [m] the profile's grid along s


class InputError(Exception):
    pass


def read_road(path):
    """(s, kappa, speed_limit) at each new s of the log, s increasing; and the run's start
    speed and duration (the log's first and last t)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}")
    need = ("t", "s", "v", "kappa", "speed_limit")
    if len(rows) < 2 or any(k not in rows[0] for k in need):
        raise InputError(f"{path}: want at least 2 rows with columns {', '.join(need)}")
    points = []
    for row in rows:
        s, kappa, limit = float(row["s"]), float(row["kappa"]), float(row["speed_limit"])
        if not all(map(math.isfinite, (s, kappa, limit))):
            raise InputError(f"{path}: a row at t = {row['t']} has a non-finite s, kappa or speed_limit")
        if not points or s > points[-1][0]:
            points.append((s, kappa, limit))
    if len(points) < 2:
        raise InputError(f"{path}: the car did not move")
    return points, float(rows[0]["v"]), float(rows[-1]["t"]) - float(rows[0]["t"])


def resampled(points, grid=GRID_M):
    """The points on a grid of `grid` along s: curvature interpolated linearly, the lower
    speed limit of the two neighbours (a limit holds from where it starts)."""
    out, j = [], 0
    s, end = points[0][0], points[-1][0]
    while s <= end:
        while j + 2 < len(points) and points[j + 1][0] <= s:
            j += 1
        (sa, ka, la), (sb, kb, lb) = points[j], points[j + 1]
        t = min(max((s - sa) / (sb - sa), 0.0), 1.0)
        out.append((s, ka + t * (kb - ka), min(la, lb)))
        s += grid
    return out


def profile_speeds(grid, a_max, v_start):
    """The largest speeds on `grid` that keep v^2 |kappa| <= a_max, the limits, and the
    friction circle between points (forward pass from v_start, then backward)."""
    v = [min(limit, math.sqrt(a_max / abs(kappa)) if kappa else limit) for _, kappa, limit in grid]
    v[0] = min(v[0], v_start)
    along = lambda i, speed: math.sqrt(max(a_max ** 2 - (speed ** 2 * grid[i][1]) ** 2, 0.0))
    for i in range(len(grid) - 1):
        ds = grid[i + 1][0] - grid[i][0]
        v[i + 1] = min(v[i + 1], math.sqrt(v[i] ** 2 + 2.0 * along(i, v[i]) * ds))
    for i in range(len(grid) - 2, -1, -1):
        ds = grid[i + 1][0] - grid[i][0]
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2.0 * along(i + 1, v[i + 1]) * ds))
    return v


def profile_time(grid, v):
    """Time along the grid at the mean of each interval's end speeds (v > 0 after the start)."""
    return sum((grid[i + 1][0] - grid[i][0]) / max(0.5 * (v[i] + v[i + 1]), 1e-9) for i in range(len(grid) - 1))


def compare(path, a_max):
    """A dict of the run's and the profile's mean speeds over the distance the run drove."""
    if not (math.isfinite(a_max) and a_max > 0):
        raise InputError(f"--a-max must be a positive number of m/s^2, got {a_max}")
    points, v_start, duration = read_road(path)
    if not duration > 0:
        raise InputError(f"{path}: the run lasted no time")
    grid = resampled(points)
    v = profile_speeds(grid, a_max, v_start)
    distance = points[-1][0] - points[0][0]
    run_mean = distance / duration
    profile_mean = distance / profile_time(grid, v)
    kappas = [k for _, k, _ in points]
    return {"distance_m": distance, "a_max": a_max, "run_mean_speed_mps": run_mean, "run_time_s": duration,
            "profile_mean_speed_mps": profile_mean, "profile_time_s": distance / profile_mean,
            "profile_max_speed_mps": max(v), "ratio": run_mean / profile_mean,
            "kappa_min": min(kappas), "kappa_max": max(kappas)}


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("log")
    parser.add_argument("--a-max", type=float, required=True, help="combined acceleration bound [m/s^2]")
    parser.add_argument("--min-ratio", type=float, help="exit 1 when the run's mean speed is below this share")
    args = parser.parse_args(argv[1:])
    try:
        r = compare(args.log, args.a_max)
    except InputError as e:
        print(f"speed_profile: {e}", file=sys.stderr)
        return 2
    print(f"{r['distance_m']:.0f} m: run {r['run_mean_speed_mps']:.2f} m/s mean ({r['run_time_s']:.1f} s), "
          f"profile at a_max {r['a_max']:g} m/s^2 {r['profile_mean_speed_mps']:.2f} m/s mean "
          f"({r['profile_time_s']:.1f} s), ratio {r['ratio']:.3f}; kappa {r['kappa_min']:.3f} to {r['kappa_max']:.3f} 1/m")
    if args.min_ratio is not None and r["ratio"] < args.min_ratio:
        print(f"FAIL the run's mean speed is {r['ratio']:.3f} of the profile's, want at least {args.min_ratio}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
