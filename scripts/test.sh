#!/usr/bin/env bash
# The whole test suite: the Rust tests, the C ABI example against the CLI, and the Python
# package (built with maturin into a venv under target/). The README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "Rust tests"
cargo test --workspace

step "C ABI: the header is current, the C example builds, runs and agrees with the CLI"
cargo build --release -p flexring-capi -p flexring-cli
cc -O2 -Wall -Werror -Icrates/flexring-capi/include examples/c/simulate.c \
    target/release/libflexring_capi.a -lm -lpthread -ldl -o target/simulate_c
./target/simulate_c | tee target/simulate_c.out
./target/release/flexring simulate --modes 30 --load-steps 100 --format json --out target/simulate_cli.json
python3 - <<'PY'
import json
c = dict(l.split("=", 1) for l in open("target/simulate_c.out").read().split() if "=" in l)
cli = json.load(open("target/simulate_cli.json"))["summary"]
for key in ("rim_lowering_m", "patch_half_angle_rad"):
    a, b = float(c[key]), cli[key]
    assert abs(a - b) <= 1e-12 * abs(b), f"{key}: C {a} vs CLI {b}"
    print(f"{key}: C {a!r} == CLI {b!r}")
PY

step "Python package: build the wheel with maturin, install it in a venv, run pytest"
python3 -m venv target/test-venv
target/test-venv/bin/pip install --quiet --disable-pip-version-check "maturin>=1.16,<2" numpy pytest
rm -rf target/wheels
target/test-venv/bin/maturin build --release --quiet -m crates/flexring-py/Cargo.toml -o target/wheels
target/test-venv/bin/pip install --quiet --force-reinstall --no-deps target/wheels/flexring-*.whl
(cd target && test-venv/bin/python ../examples/python/quickstart.py)
target/test-venv/bin/python benchmarks/python_overhead.py target/release/flexring
FLEXRING_BIN="$PWD/target/release/flexring" target/test-venv/bin/python -m pytest -q tests/python
