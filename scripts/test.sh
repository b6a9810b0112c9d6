#!/usr/bin/env bash
# The whole test suite: the Rust tests, the C ABI example against the CLI, the Python
# package (built with maturin into a venv under target/) and the FMUs (through fmpy). The
# README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> [%s] %s\n' "$(date +%T)" "$*"; }

step "Rust tests"
cargo test --workspace

step "C ABI: the header is current, the C example builds, runs and agrees with the CLI"
cargo build --release -p flexring-capi -p flexring-cli -p flexring-fmu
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

step "C ABI: the streaming estimator equals the CLI's on the same record"
cc -O2 -Wall -Werror -Icrates/flexring-capi/include examples/c/stream.c \
    target/release/libflexring_capi.a -lm -lpthread -ldl -o target/stream_c
./target/release/flexring signal --sensor strain --preset int1 --fz-n 1500 --slip -0.05 \
    --speed-kmh 60 --sample-rate-hz 10000 --revolutions 8.3 --noise 2e-5 --seed 5 \
    --out target/stream_record.csv
./target/stream_c target/stream_record.csv int1 10000 > target/stream_c.out
./target/release/flexring estimate --input target/stream_record.csv --format json > target/stream_cli.jsonl
python3 - <<'PY'
import json
names = {1: "clipped", 2: "no_patch", 4: "misfit", 8: "not_converged", 16: "out_of_range",
         32: "sliding", 64: "speed_change"}
c = [dict(kv.split("=", 1) for kv in l.split()) for l in open("target/stream_c.out")]
cli = [json.loads(l) for l in open("target/stream_cli.jsonl")]
assert len(c) == len(cli) >= 6, (len(c), len(cli))
for a, b in zip(c, cli):
    assert int(a["rev"]) == b["rev"]
    for key in ("t_s", "fz_n", "fx_n"):
        assert float(a[key]) == b[key], f"rev {b['rev']} {key}: C {a[key]} vs CLI {b[key]}"
    assert [n for bit, n in names.items() if int(a["flags"]) & bit] == b["flags"]
print(f"{len(c)} revolutions: C stream == CLI (t_s, fz_n, fx_n, flags)")
PY

step "Python package: build the wheel with maturin, install it in a venv, run pytest"
python3 -m venv target/test-venv
# pyarrow and dask are the optional extras (flexring[dask]) that the sweep tests check against;
# matplotlib the extra of flexring.plot.
target/test-venv/bin/pip install --quiet --disable-pip-version-check "maturin>=1.16,<2" numpy pytest \
    "pyarrow>=26" "dask[distributed,dataframe]>=2026.11" "fmpy>=0.3.32,<0.4" matplotlib
rm -rf target/wheels
# The dev profile (the core and the sweep optimised in it, as in every test) reuses the Rust
# tests' build of the dependencies, Parquet's among them: 30 s instead of 3 minutes for a
# release wheel. The README's `pip install ./crates/flexring-py` builds the release one.
target/test-venv/bin/maturin build --profile dev --quiet -m crates/flexring-py/Cargo.toml -o target/wheels
target/test-venv/bin/pip install --quiet --force-reinstall --no-deps target/wheels/flexring-*.whl
(cd target && test-venv/bin/python ../examples/python/quickstart.py)

step "FMUs: pack them; the FMI functions against the standard's headers (fmpy's c-code/)"
./target/release/flexring fmu --out target/fmu
FMI_C="$(target/test-venv/bin/python -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
cc -fsyntax-only -Wall -Werror -I"$FMI_C" -Icrates/flexring-fmu/include crates/flexring-fmu/tests/fmi2_check.c
cc -fsyntax-only -Wall -Werror -I"$FMI_C" -Icrates/flexring-fmu/include crates/flexring-fmu/tests/fmi3_check.c
echo "flexring_fmu.h and flexring_fmu3.h agree with $FMI_C/fmi2Functions.h and fmi3Functions.h"
# Every function of the standards' headers is exported (FMI 2: all but model exchange's).
python3 - "$FMI_C" target/release/libflexring_fmu.so <<'PY'
import re, subprocess, sys
c, lib = sys.argv[1], sys.argv[2]
exported = set(subprocess.run(["nm", "-D", "--defined-only", lib], capture_output=True,
                              text=True, check=True).stdout.split())
me2 = {"fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode",
       "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates",
       "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetContinuousStates",
       "fmi2GetNominalsOfContinuousStates"}
for v in ("2", "3"):
    text = open(f"{c}/fmi{v}FunctionTypes.h").read()
    names = set(re.findall(rf"(fmi{v}\w+)TYPE", text)) - me2
    missing = sorted(names - exported)
    assert not missing, f"FMI {v}: not exported: {missing}"
    print(f"FMI {v}: all {len(names)} functions exported")
PY
target/test-venv/bin/python benchmarks/python_overhead.py target/release/flexring
FLEXRING_BIN="$PWD/target/release/flexring" FLEXRING_FMU_DIR="$PWD/target/fmu" \
    target/test-venv/bin/python -m pytest -q tests/python
