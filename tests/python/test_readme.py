"""Every Python snippet of the README runs as printed (#25 item 3: the Dask one failed as a
script and named an undefined `grid`): each ```python block is written to a file and run
with this interpreter, in a folder holding what the README says the snippets read (two
records made by `flexring signal`, and the FMUs under target/fmu)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))


def snippets():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^```python\n(.*?)^```", text, re.M | re.S)
    assert len(blocks) >= 4, len(blocks)
    return blocks


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("readme")
    for name in ("rec1.csv", "rec2.parquet"):
        subprocess.run([BIN, "signal", "--sensor", "strain", "--preset", "int1", "--fz-n", "1500",
                        "--speed-kmh", "60", "--sample-rate-hz", "10000", "--revolutions", "5",
                        "--noise", "2e-5", "--out", str(d / name)], check=True, capture_output=True)
    (d / "target").symlink_to(ROOT / "target")
    return d


@pytest.mark.parametrize("i", range(len(snippets())))
def test_the_readme_snippet_runs(i, folder):
    code = snippets()[i]
    if "dask" in code:
        pytest.importorskip("dask.distributed")
    if "fmpy" in code:
        pytest.importorskip("fmpy")
        assert (folder / "target" / "fmu" / "flexring_sensor.fmu").is_file(), "run flexring fmu first"
    path = folder / f"snippet_{i}.py"
    path.write_text(code)
    out = subprocess.run([sys.executable, str(path)], cwd=folder, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, f"README snippet {i}:\n{code}\n{out.stderr[-3000:]}"
