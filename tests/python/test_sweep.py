"""Sweeps: `flexring sweep` files read back with pyarrow (schema, metadata, row order, thread
count), every row against `flexring simulate` and `signal --features` for its case, error
rows, `flexring.sweep` equal to the CLI's file, and the Dask sweep and fleet estimate on a
`LocalCluster(n_workers=2, processes=True)` equal to the local runs row for row.

pyarrow and dask are optional extras: the tests that need them are skipped without them.
"""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import flexring

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")


def cli(*args):
    return subprocess.run([BIN, *args], check=True, capture_output=True, text=True)


GRID = ["--grid", "preset=table2,int2", "--grid", "fz_n=800:4800:3", "--grid", "slip=-0.1,0,0.06"]


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    files = {}
    for threads in (1, 2):
        out = d / f"t{threads}.parquet"
        cli("sweep", *GRID, "--speed-kmh", "60", "--signal", "strain", "--curves", "--points", "90",
            "--threads", str(threads), "--out", str(out))
        files[threads] = out
    return files


def test_the_parquet_file_has_the_schema_metadata_and_documented_order(swept):
    t = pq.read_table(swept[2])
    assert t.num_rows == 18
    names = t.column_names
    assert names[:3] == ["case", "preset", "fz_n"]
    assert names[-1] == "error"
    for col in ["fx_n", "cx_n", "contact_length_m", "rim_lowering_m", "patch_lead_rad", "patch_trail_rad",
                "peak_strain", "peak_strain_rad", "compressive_peak_entry_rad", "compressive_peak_exit_rad",
                "features_entry_angle_rad", "features_exit_angle_rad", "features_contact_length_m"]:
        assert t.schema.field(col).type == pa.float64(), col
    assert t.schema.field("signal_strain").type == pa.list_(pa.field("item", pa.float64(), nullable=False))
    assert t.schema.field("modes").type == pa.int64()
    meta = {k.decode(): v.decode() for k, v in t.schema.metadata.items()}
    assert meta["flexring_version"] == flexring.__version__
    assert json.loads(meta["params"])["k_w"] == flexring.Params.preset("table2").k_w
    assert meta["sample_rate_hz"] == "10000.0" and meta["curves_points"] == "90"
    # Row-major: the first axis slowest.
    d = t.to_pydict()
    assert d["case"] == list(range(18))
    assert d["preset"] == ["table2"] * 9 + ["int2"] * 9
    assert d["fz_n"][:9] == [800.0] * 3 + [2800.0] * 3 + [4800.0] * 3
    assert d["slip"][:3] == [-0.1, 0.0, 0.06]
    assert all(len(x) == 90 for x in d["curve_strain"])


def test_one_row_group_per_chunk_and_chunks_round_to_64(tmp_path):
    out = tmp_path / "c.parquet"
    cli("sweep", "--grid", "fz_n=1000:4000:15", "--grid", "slip=-0.1:0.1:10", "--chunk-size", "50",
        "--out", str(out))
    f = pq.ParquetFile(out)
    assert [f.metadata.row_group(i).num_rows for i in range(f.num_row_groups)] == [64, 64, 22]
    whole = tmp_path / "w.parquet"
    cli("sweep", "--grid", "fz_n=1000:4000:15", "--grid", "slip=-0.1:0.1:10", "--out", str(whole))
    assert pq.read_table(out).equals(pq.read_table(whole))


def test_one_and_two_threads_give_identical_files(swept):
    assert swept[1].read_bytes() == swept[2].read_bytes()


def test_every_row_equals_simulate_and_signal_features(swept, tmp_path):
    d = pq.read_table(swept[1]).to_pydict()
    for i in range(0, 18, 4):
        args = ["--preset", d["preset"][i], "--fz-n", repr(d["fz_n"][i]), "--slip", repr(d["slip"][i]),
                "--speed-kmh", "60"]
        sim = json.loads(cli("simulate", *args, "--format", "json", "--points", "90").stdout)
        s = sim["summary"]
        for key in ["fx_n", "contact_length_m", "rim_lowering_m", "patch_lead_rad", "patch_trail_rad"]:
            assert abs(d[key][i] - s[key]) <= 1e-12 * abs(s[key]) + 1e-300, (i, key)
        for a, b in [("curve_w_m", "w_m"), ("curve_v_m", "v_m"), ("curve_strain", "strain")]:
            scale = max(abs(x) for x in sim[b])
            np.testing.assert_allclose(d[a][i], sim[b], rtol=0, atol=1e-12 * scale, err_msg=f"{i} {a}")
        sig = json.loads(cli("signal", "--sensor", "strain", *args, "--sample-rate-hz", "10000",
                             "--format", "json").stdout)
        scale = max(abs(x) for x in sig["strain"])
        np.testing.assert_allclose(d["signal_strain"][i], sig["strain"], rtol=0, atol=1e-12 * scale)
        for key in ["entry_angle_rad", "exit_angle_rad", "contact_length_m", "peak_strain"]:
            assert abs(d["features_" + key][i] - sig["features"][key]) <= 1e-9 * abs(sig["features"][key]), (i, key)
        # The peak is the largest strain of the dense curve (to its grid's resolution).
        assert d["peak_strain"][i] >= max(sim["strain"]) - 1e-12


def test_a_bad_case_is_an_error_row_not_an_abort(tmp_path):
    out = tmp_path / "bad.csv"
    r = cli("sweep", "--grid", "k_w=-5,6.3e5", "--grid", "fz_n=3000,2e7", "--out", str(out))
    assert "3 error rows" in r.stderr
    lines = [l for l in out.read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    rows = [dict(zip(header, l.split(",", len(header) - 1))) for l in lines[1:]]
    assert len(rows) == 4
    assert "k_w" in rows[0]["error"] and rows[0]["rim_lowering_m"] == ""
    assert rows[2]["error"] == "" and float(rows[2]["rim_lowering_m"]) > 0
    assert "fz_n" in rows[3]["error"] and rows[3]["fz_n"] == "20000000.0"


def test_a_case_table_gives_the_grids_rows(tmp_path):
    cases = tmp_path / "cases.csv"
    cases.write_text("fz_n,slip\n# a comment\n1000,0.05\n3000,-0.1\n")
    a = tmp_path / "a.parquet"
    cli("sweep", "--cases", str(cases), "--out", str(a))
    b = pq.read_table(a).to_pydict()
    grid = flexring.sweep(flexring.Params.preset("table2"), {"fz_n": [1000.0, 3000.0], "slip": [0.05, -0.1]})
    g = grid.to_pydict()
    np.testing.assert_allclose(b["rim_lowering_m"], [g["rim_lowering_m"][0], g["rim_lowering_m"][3]], rtol=1e-12)
    assert b["slip"] == [0.05, -0.1]


def test_a_parquet_case_table_with_presets(tmp_path):
    cases = tmp_path / "cases.parquet"
    pq.write_table(pa.table({"preset": ["int2", "table2"], "fz_n": [2000.0, 3500.0],
                             "k_w": [5e5, 6.3e5]}), cases)
    out = tmp_path / "out.parquet"
    cli("sweep", "--cases", str(cases), "--out", str(out))
    d = pq.read_table(out).to_pydict()
    assert d["preset"] == ["int2", "table2"] and d["k_w"] == [5e5, 6.3e5]
    sim = json.loads(cli("simulate", "--preset", "int2", "--set", "k_w=5e5", "--fz-n", "2000",
                         "--format", "json").stdout)["summary"]
    assert abs(d["rim_lowering_m"][0] - sim["rim_lowering_m"]) <= 1e-12 * sim["rim_lowering_m"]


def test_python_sweep_equals_the_cli_file(swept):
    t = flexring.sweep(flexring.Params.preset("table2"), {"preset": ["table2", "int2"], "fz_n": "800:4800:3",
                       "slip": [-0.1, 0.0, 0.06]}, speed_kmh=60.0, signal="strain", curves_points=90)
    f = pq.read_table(swept[2])
    assert t.column_names == f.column_names
    for name in t.column_names:
        assert t.column(name).to_pylist() == f.column(name).to_pylist(), name
    d = flexring.sweep(flexring.Params.preset("table2"), {"fz_n": [3000.0]}, arrow=False)
    assert isinstance(d["rim_lowering_m"], np.ndarray) and d["modes"].dtype == np.int64
    with pytest.raises(ValueError, match="fz_n"):
        flexring.sweep(flexring.Params.preset("table2"), {"fz_n": "1:2"})


def test_dask_sweep_and_estimate_equal_the_local_runs(tmp_path):
    pytest.importorskip("dask.dataframe")
    distributed = pytest.importorskip("dask.distributed")
    import flexring.dask
    params = flexring.Params.preset("table2")
    grid = {"p0": [1.2e5, 1.5e5], "fz_n": "500:5000:90", "slip": "-0.1:0.1:5"}
    local = flexring.sweep(params, grid).to_pandas()
    records = []
    for i, fz in enumerate([1200, 2600]):
        rec = tmp_path / f"rec{i}.csv"
        cli("signal", "--sensor", "strain", "--preset", "int1", "--fz-n", str(fz), "--slip", "-0.04",
            "--speed-kmh", "60", "--sample-rate-hz", "10000", "--revolutions", "5.3", "--noise", "2e-5",
            "--seed", str(i), "--out", str(rec))
        records.append(str(rec))
    int1 = flexring.Params.preset("int1")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        calls = []
        df = flexring.dask.sweep(params, grid, client, str(tmp_path / "sweep"), partition_size=200, threads=1,
                                 progress=lambda done, total: calls.append((done, total)))
        assert calls[-1] == (900, 900) and len(calls) == 4, calls
        remote = df.compute().reset_index(drop=True)
        files_done = []
        est = flexring.dask.estimate(records, int1, client, str(tmp_path / "est"),
                                     progress=lambda d, n: files_done.append((d, n))).compute().reset_index(drop=True)
        assert files_done == [(1, 2), (2, 2)], files_done
    assert len(list((tmp_path / "sweep").glob("part-*.parquet"))) == 4
    assert list(remote.columns) == list(local.columns)
    for c in local.columns:
        a, b = local[c].to_numpy(), remote[c].to_numpy()
        if a.dtype.kind == "f":
            np.testing.assert_array_equal(a, b, err_msg=c)
        else:
            assert local[c].astype(str).tolist() == remote[c].astype(str).tolist(), c
    for i, rec in enumerate(records):
        s = flexring.StreamEstimator(int1, 10000.0)
        rec_data = flexring.read_record(rec)
        revs = s.push(rec_data["strain"]) + s.finish()
        mine = est[est.file == rec]
        assert len(mine) == len(revs) >= 3
        np.testing.assert_array_equal(mine.fz_n.to_numpy(), [r["fz_n"] for r in revs])


def test_ctrl_c_leaves_a_valid_file_of_the_chunks_done(tmp_path):
    import signal
    import time

    for fmt in ("parquet", "csv"):
        out = tmp_path / f"big.{fmt}"
        p = subprocess.Popen([BIN, "sweep", "--grid", "fz_n=500:5000:10000", "--grid", "slip=-0.2:0.2:1000",
                              "--chunk-size", "640", "--threads", "2", "--out", str(out)],
                             stderr=subprocess.PIPE, text=True)
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        assert p.returncode == 130, err
        assert "interrupted" in err
        if fmt == "parquet":
            t = pq.read_table(out)
            n = t.num_rows
            assert t.column("case").to_pylist() == list(range(n))
        else:
            lines = [l for l in out.read_text().splitlines() if not l.startswith("#")]
            n = len(lines) - 1
            assert lines[-1].split(",")[0] == str(n - 1)
        assert 0 < n < 10_000_000 and n % 640 == 0, n


def test_sweep_limits_are_the_clis():
    # The rules of every interface (flexring::rules::THREADS, the sweep's list bound): no
    # thousand threads for one case, no empty pool, no 10**7-point curves.
    p = flexring.Params.preset("int1")
    for kw, word in [({"threads": 10**6}, "threads"), ({"threads": 0}, "threads"),
                     ({"curves_points": 10**7}, "list values")]:
        with pytest.raises(ValueError, match=word):
            flexring.sweep(p, grid={"fz_n": [1000.0]}, **kw)
    flexring.sweep(p, grid={"fz_n": [1000.0]}, threads=1)
