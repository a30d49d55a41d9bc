#!/usr/bin/env python3
"""Where a run's coverage of the truth is missing.

Reads the CSV of `mcq_ground coverage RUN --truth T.bt --unknown-csv U.csv`
(the truth cells the final map does not know, with their column's lowest and
highest truth cell) and, optionally, the run's telemetry.csv, and prints the
unknown cells grouped

  - by class (the truth's free air or occupied wall shell),
  - by height in their column: floor band (within BAND m of the column's
    lowest truth cell), ceiling band (within BAND of its highest), between,
  - by absolute height (2 m bins),
  - by 10 m x 10 m tile, the largest first, with the horizontal distance from
    the tile's centre to the nearest point flown (telemetry) and the heights
    flown within 5 m of it.

Usage: coverage_gaps.py U.csv [--telemetry RUN/telemetry.csv] [--band 1.0]
       [--cell 0.2] [--tiles 15]
"""
import argparse
import csv
import math
import sys
from collections import defaultdict


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("unknown_csv")
    ap.add_argument("--telemetry", help="the run's telemetry.csv (distance of each tile from the flight path)")
    ap.add_argument("--band", type=float, default=1.0, help="floor / ceiling band, m (default 1.0)")
    ap.add_argument("--cell", type=float, default=0.2, help="cell edge, m (volume = cells x cell^3)")
    ap.add_argument("--tiles", type=int, default=15, help="tiles listed (default 15)")
    a = ap.parse_args()

    v = a.cell ** 3
    n = 0
    by_class = defaultdict(int)
    by_band = defaultdict(int)
    by_z = defaultdict(int)
    tiles = defaultdict(lambda: defaultdict(int))
    try:
        with open(a.unknown_csv, newline="") as f:
            for row in csv.DictReader(f):
                x, y, z = float(row["x_m"]), float(row["y_m"]), float(row["z_m"])
                lo, hi = float(row["column_min_z_m"]), float(row["column_max_z_m"])
                occ = row["occupied"] == "1"
                n += 1
                by_class["occupied" if occ else "free"] += 1
                band = "floor" if z - lo < a.band else ("ceiling" if hi - z < a.band else "between")
                by_band[band] += 1
                by_z[math.floor(z / 2.0) * 2] += 1
                t = tiles[(math.floor(x / 10.0), math.floor(y / 10.0))]
                t["n"] += 1
                t[band] += 1
                t["zmin"] = min(t.get("zmin", 1e9), z)
                t["zmax"] = max(t.get("zmax", -1e9), z)
    except (OSError, KeyError, ValueError) as e:
        print(f"coverage_gaps: {a.unknown_csv}: {e}", file=sys.stderr)
        return 2

    path = []
    if a.telemetry:
        with open(a.telemetry, newline="") as f:
            for row in csv.DictReader(f):
                if row["phase"] in ("explore", "reposition", "homing"):
                    path.append((float(row["x_m"]), float(row["y_m"]), float(row["z_m"])))

    print(f"unknown truth cells: {n} ({n * v:.0f} m^3)")
    for k in sorted(by_class):
        print(f"  {k:9s} {by_class[k]:8d} ({by_class[k] * v:8.0f} m^3, {100.0 * by_class[k] / max(n, 1):5.1f} %)")
    print(f"height in the column (band {a.band} m):")
    for k in ("floor", "between", "ceiling"):
        print(f"  {k:9s} {by_band[k]:8d} ({by_band[k] * v:8.0f} m^3, {100.0 * by_band[k] / max(n, 1):5.1f} %)")
    print("absolute height, 2 m bins:")
    for z in sorted(by_z):
        print(f"  z [{z:4d}, {z + 2:4d}) m {by_z[z]:8d} ({by_z[z] * v:7.0f} m^3)")
    print(f"largest 10 m tiles (x, y of the lower corner):")
    print("   x0    y0   m^3  floor between ceiling  z range         dist flown  z flown near")
    for (i, j), t in sorted(tiles.items(), key=lambda kv: -kv[1]["n"])[: a.tiles]:
        cx, cy = 10 * i + 5, 10 * j + 5
        extra = ""
        if path:
            d = min(math.hypot(p[0] - cx, p[1] - cy) for p in path)
            near = [p[2] for p in path if math.hypot(p[0] - cx, p[1] - cy) < 5.0]
            zf = f"{min(near):5.1f}..{max(near):5.1f}" if near else "   --"
            extra = f"  {d:8.1f} m  {zf}"
        print(f"  {10 * i:4d} {10 * j:5d} {t['n'] * v:5.0f} {t['floor'] * v:6.0f} {t['between'] * v:7.0f} "
              f"{t['ceiling'] * v:7.0f}  {t['zmin']:6.1f}..{t['zmax']:5.1f}{extra}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
