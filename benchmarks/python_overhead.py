"""Python call overhead of the reference simulate case (BENCHMARKS.md).

Times `Model.simulate(3000, patch_half_angle_rad=phi_r)` (Table 2, distributed load, 100 load steps,
30 modes, w/v/strain/x/z at 360 points; patch fixed as in the Rust reference case) and
compares it with the Rust fast path timed in the same run by `flexring bench`.

    python benchmarks/python_overhead.py [path/to/flexring]
"""

import json
import statistics
import subprocess
import sys
import time

import flexring

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/flexring"

model = flexring.Model(flexring.Params.preset("table2"), modes=30, load_steps=100)  # the reference case
phi_r = model.simulate(3000.0).summary["patch_half_angle_rad"]

def sample(batch=2000):
    t = time.perf_counter_ns()
    for _ in range(batch):
        model.simulate(3000.0, patch_half_angle_rad=phi_r)
    return (time.perf_counter_ns() - t) / batch

for _ in range(3):
    sample(500)  # warm-up
py_ns = statistics.median(sample() for _ in range(31))
rust = json.loads(subprocess.run([BIN, "bench", "--format", "json", "--samples", "31"],
                                 check=True, capture_output=True, text=True).stdout)
print(f"python Model.simulate (reference case): {py_ns / 1e3:.2f} us")
print(f"rust fast path (flexring bench):         {rust['fast_ns'] / 1e3:.2f} us")
print(f"overhead:                                {(py_ns - rust['fast_ns']) / 1e3:.2f} us")
