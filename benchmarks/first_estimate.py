"""When does `flexring estimate` print its first revolution, without `--speed-kmh`?

For each record (sensor, preset, speed, noise; 2000 N, 10 kHz, mounted at the top), the
fewest samples after which the first estimate is out, found by bisection (to 32 samples) on
the rows fed to `estimate` through standard input, in revolutions of samples:

    python3 benchmarks/first_estimate.py [path/to/flexring]
"""

import math
import subprocess
import sys
import tempfile
from pathlib import Path

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/flexring"
RADIUS = {"int1": 0.23, "int2": 0.3, "table2": 0.3}
CASES = [
    ("strain", "int1", 60, ["--noise", "2e-5"]),
    ("strain", "table2", 60, ["--noise", "1e-5"]),
    ("laser", "int2", 60, ["--noise", "1e-5"]),
    ("accel", "int1", 30, ["--noise", "0.5"]),
    ("accel", "table2", 80, ["--noise", "1"]),
]


def first_estimate(sensor, preset, speed, extra, path):
    subprocess.run(
        [BIN, "signal", "--sensor", sensor, "--preset", preset, "--fz-n", "2000",
         "--speed-kmh", str(speed), "--sample-rate-hz", "10000", "--revolutions", "4",
         "--out", str(path), *extra],
        check=True, capture_output=True)
    lines = path.read_text().splitlines()
    head = [l for l in lines if l.startswith("#") or l.startswith("t")]
    data = [l for l in lines if not (l.startswith("#") or l.startswith("t"))]
    per_rev = 2 * math.pi * RADIUS[preset] / (speed / 3.6) * 10_000

    def first(n):
        out = subprocess.run([BIN, "estimate"], input="\n".join(head + data[:n]) + "\n",
                             capture_output=True, text=True).stdout.splitlines()
        return out[1] if len(out) > 1 else None

    lo, hi = 64, len(data)
    if first(hi) is None:
        return None, None
    while hi - lo > 32:
        mid = (lo + hi) // 2
        if first(mid) is None:
            lo = mid
        else:
            hi = mid
    return hi / per_rev, first(hi)


with tempfile.TemporaryDirectory() as d:
    print("| sensor | preset | speed [km/h] | first estimate after [revolutions] | its Fz [N] (2000) | flags |")
    print("|---|---|---|---|---|---|")
    for sensor, preset, speed, extra in CASES:
        revs, line = first_estimate(sensor, preset, speed, extra, Path(d) / "r.csv")
        cols = line.split(",") if line else ["", "", "nan"] + [""] * 8
        print(f"| {sensor} | {preset} | {speed} | {revs:.2f} | {float(cols[2]):.1f} | {cols[-1]} |")
