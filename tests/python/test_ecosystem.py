"""The habits of the ecosystem (#25, items 4, 5 and 7): numpy broadcasting in ``Model.simulate``
and ``signal`` (equal to a loop), revolutions as Arrow tables and pandas DataFrames with units,
units as the field metadata of every Parquet column the CLI writes, a record's conditions in
the Arrow schema (pyarrow's and pandas' view), numbers as numbers, and rig files' columns."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import flexring

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))
TABLE2 = flexring.Params.preset("table2")


def cli(*args):
    return subprocess.run([BIN, *args], check=True, capture_output=True, text=True)


def test_simulate_over_arrays_equals_a_loop():
    m = flexring.Model(TABLE2, speed_kmh=40.0)
    fz = np.array([900.0, 2100.0, 3600.0])
    slip = np.array([[-0.03], [0.0], [0.05]])
    r = m.simulate(fz, slip)
    assert r["fx_n"].shape == (3, 3) and r["strain"].shape == (3, 3, 360)
    for i in range(3):
        for j in range(3):
            one = m.simulate(float(fz[j]), float(slip[i, 0]))
            for k in ["fz_n", "slip", "fx_n", "contact_length_m", "rim_lowering_m", "patch_half_angle_rad"]:
                assert r[k][i, j] == pytest.approx(one.summary[k], rel=1e-9, abs=1e-12), k
            np.testing.assert_allclose(r["strain"][i, j], one.strain, rtol=0, atol=1e-12)
            np.testing.assert_allclose(r["w_m"][i, j], one.w_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(r["phi_rad"], m.simulate(1000.0).phi_rad, rtol=0, atol=1e-15)
    # A scalar Fz with an array of slips broadcasts too; a given patch does not vectorise.
    assert m.simulate(3000.0, [0.0, 0.01])["fx_n"].shape == (2,)
    with pytest.raises(TypeError, match="geometric patch"):
        m.simulate(fz, patch_half_angle_rad=0.1)


def test_signal_over_arrays_equals_the_scalar_calls():
    fz, speed = np.array([1500.0, 3000.0]), np.array([[30.0], [80.0]])
    s = flexring.signal(TABLE2, "strain", fz_n=fz, speed_kmh=speed, sample_rate_hz=5000.0)
    assert s["strain"].shape == (2, 2) and s["features_contact_length_m"].shape == (2, 2)
    for i in range(2):
        for j in range(2):
            one = flexring.signal(TABLE2, "strain", fz_n=float(fz[j]), speed_kmh=float(speed[i, 0]),
                                  sample_rate_hz=5000.0)
            np.testing.assert_allclose(s["strain"][i, j], one["strain"], rtol=0, atol=1e-12)
            assert s["features_contact_length_m"][i, j] == pytest.approx(
                one["features"]["contact_length_m"], rel=1e-9)
            np.testing.assert_allclose(s["t_s"][i, j], one["t_s"], rtol=0, atol=1e-15)
            np.testing.assert_allclose(s["phi_rad"][i, j], one["phi_rad"], rtol=0, atol=1e-12)
    # Another sensor's features (NaN in every case) are left out, as the scalar call does.
    assert not any(k.startswith("features_peak_to_peak") for k in s)
    with pytest.raises(TypeError, match="loop over the cases"):
        flexring.signal(TABLE2, "strain", fz_n=fz, speed_kmh=60.0, sample_rate_hz=5000.0, noise=1e-6)


def test_arrays_follow_numpys_habits_and_the_old_names():
    m = flexring.Model(TABLE2, speed_kmh=40.0)
    # Empty in, empty out, with the keys and trailing shapes of a case.
    r = m.simulate(np.array([]))
    assert r["fx_n"].shape == (0,) and r["strain"].shape == (0, 360) and len(r["phi_rad"]) == 360
    s = flexring.signal(TABLE2, "strain", fz_n=np.zeros((0, 2)), speed_kmh=60.0,
                        sample_rate_hz=5000.0)
    assert s["strain"].shape == (0, 2) and s["t_s"].shape == (0, 2)
    # Only real numbers.
    for bad in (np.array([True, False]), np.array(["1000", "2000"]), np.array([1000 + 0j])):
        with pytest.raises(TypeError, match="real numbers"):
            m.simulate(bad)
    # The deprecated names take arrays too, with their warning.
    with pytest.warns(DeprecationWarning, match="fz_n"):
        r = m.simulate(fz=np.array([1000.0, 2000.0]))
    assert r["fx_n"].shape == (2,)
    with pytest.warns(DeprecationWarning, match="sample_rate_hz"):
        s = flexring.signal(TABLE2, "strain", fz_n=np.array([1000.0, 2000.0]), speed_kmh=60.0,
                            sample_rate=5000.0)
    assert s["strain"].shape == (2,)


def test_a_slice_of_revolutions_is_revolutions():
    sig = flexring.signal(TABLE2, "strain", fz_n=3000.0, speed_kmh=60.0, sample_rate_hz=5000.0,
                          revolutions=4.5)
    est = flexring.StreamEstimator(TABLE2, 5000.0)
    revs = est.push(sig["strain"]) + est.finish()
    assert isinstance(revs[1:], flexring.Rows) and len(revs[1:]) == len(revs) - 1
    assert revs[1:].to_arrow().num_rows == len(revs) - 1
    assert isinstance(revs[0], dict)


def test_revolutions_as_arrow_and_pandas_with_units_and_integers():
    pa = pytest.importorskip("pyarrow")
    pytest.importorskip("pandas")
    x = flexring.signal(TABLE2, "strain", fz_n=3000.0, speed_kmh=60.0, sample_rate_hz=5000.0, revolutions=4.5)
    est = flexring.StreamEstimator(TABLE2, 5000.0)
    revs = est.push(x["strain"]) + est.finish()
    assert isinstance(revs, flexring.Rows) and len(revs) >= 3
    t = revs.to_arrow()
    assert t.column_names[:4] == ["rev", "t_s", "first_sample", "samples"]
    assert t.column_names == list(flexring._flexring.REVOLUTION_KEYS)
    for name in ["rev", "first_sample", "samples", "iterations"]:
        assert t.schema.field(name).type == pa.int64(), name
    assert t.schema.field("flags").type == pa.list_(pa.string())
    for f in t.schema:
        unit = flexring.unit_of(f.name)
        assert (f.metadata or {}).get(b"unit") == (unit.encode() if unit else None), f.name
    assert t.column("fz_n").to_pylist() == [r["fz_n"] for r in revs]
    assert t.column("error").null_count == len(revs)
    df = revs.to_pandas()
    assert str(df["rev"].dtype) == "Int64" and df.attrs["units"]["fz_n"] == "N"
    # No revolution: the same columns.
    assert flexring.Rows([]).to_arrow().column_names == t.column_names


def test_every_parquet_column_has_its_unit_and_the_conditions_are_in_the_schema(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    rec = tmp_path / "rec.parquet"
    cli("signal", "--sensor", "strain", "--preset", "int1", "--fz-n", "1500", "--speed-kmh", "60",
        "--sample-rate-hz", "5000", "--out", str(rec))
    sw = tmp_path / "sweep.parquet"
    cli("sweep", "--grid", "fz_n=500:3000:3", "--grid", "slip=0,0.05", "--speed-kmh", "60", "--signal", "strain",
        "--curves", "--points", "16", "--out", str(sw))
    for path in (rec, sw):
        schema = pq.read_schema(path)
        for f in schema:
            unit = flexring.unit_of(f.name)
            assert (f.metadata or {}).get(b"unit") == (unit.encode() if unit else None), (path.name, f.name)
    unitless = {f.name for f in pq.read_schema(sw) if not f.metadata}
    assert unitless == {"case", "modes", "load_steps", "error"}, unitless
    meta = {k.decode(): v.decode() for k, v in pq.read_schema(rec).metadata.items() if not k.startswith(b"ARROW")}
    assert float(meta["fz_n"]) == 1500.0 and meta["sensor"] == "strain", meta
    # pandas sees them through pyarrow.
    assert float(pq.read_table(rec).schema.metadata[b"speed_kmh"]) == 60.0
    # A sweep's axes are not listed as its scalars; the other defaults are.
    smeta = pq.read_schema(sw).metadata
    assert b"fz_n" not in smeta and b"slip" not in smeta and smeta[b"speed_kmh"] == b"60.0"


def test_conditions_are_numbers_in_json_and_python(tmp_path):
    out = json.loads(cli("signal", "--sensor", "strain", "--fz-n", "1500", "--speed-kmh", "60",
                         "--sample-rate-hz", "5000", "--format", "json").stdout)
    c = out["conditions"]
    assert c["fz_n"] == 1500 and c["speed_kmh"] == 60 and isinstance(c["sensor"], str), c
    rec = tmp_path / "r.csv"
    cli("signal", "--sensor", "strain", "--fz-n", "1500", "--speed-kmh", "60", "--sample-rate-hz", "5000",
        "--out", str(rec))
    cond = flexring.read_record(str(rec))["conditions"]
    assert cond["fz_n"] == 1500.0 and cond["gravity"] is False, cond


def rig_file(path, header, units_row=None, scale=1e6, sep=","):
    """A strain record as a rig writes it: microstrain, a header of its own."""
    x = flexring.signal(flexring.Params.preset("int1"), "strain", fz_n=500.0, speed_kmh=10.0,
                        sample_rate_hz=2000.0, revolutions=2.0)
    lines = [sep.join(header)]
    if units_row:
        lines.append(sep.join(units_row))
    lines += [f"{float(t)!r}{sep}{float(e) * scale!r}" for t, e in zip(x["t_s"], x["strain"])]
    path.write_text("\n".join(lines) + "\n")
    return x


@pytest.mark.parametrize("header,units_row,opts", [
    (["Time [s]", "DMS1 [µε]"], None, {}),
    (["Time [s]", "DMS1 [µε]"], None, {"signal_column": "DMS1"}),
    (["Time", "Strain [microstrain]"], None, {}),
    (["Time", "Strain [um/m]"], None, {}),
    (["Time", "DMS1"], ["s", "µε"], {}),
])
def test_rig_columns_are_found(tmp_path, header, units_row, opts):
    rig = tmp_path / "rig.csv"
    x = rig_file(rig, header, units_row)
    r = flexring.read_record(str(rig), **opts)
    assert r["sensor"] == "strain" and len(r["strain"]) == len(x["strain"])
    np.testing.assert_allclose(r["strain"], x["strain"], rtol=1e-12, atol=1e-18)
    plain = tmp_path / "plain.csv"
    rig_file(plain, ["Time", "Strain"], scale=1.0)
    np.testing.assert_allclose(flexring.read_record(str(plain))["strain"], x["strain"], rtol=1e-12)


def test_fit_takes_a_rig_file_with_its_conditions_beside_it(tmp_path):
    rig = tmp_path / "rig.csv"
    rig_file(rig, ["Time [s]", "DMS1 [µε]"])
    int1 = flexring.Params.preset("int1")
    report = flexring.fit([f"{rig}:fz_n=500,speed_kmh=10"], ["k_w"], int1, starts=1)
    assert report["params"].k_w == pytest.approx(int1.k_w, rel=1e-3), report["params"].k_w


def test_a_sweep_reports_its_progress_and_a_raising_callback_stops_it():
    seen = []
    t = flexring.sweep(TABLE2, {"fz_n": "500:5000:64", "slip": "-0.1:0.1:16"}, arrow=False,
                       progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (1024, 1024) and all(b == 1024 for _, b in seen)
    assert len(t["fx_n"]) == 1024

    def stop(done, total):
        raise KeyboardInterrupt("enough")

    with pytest.raises(KeyboardInterrupt, match="enough"):
        flexring.sweep(TABLE2, {"fz_n": "500:5000:64"}, progress=stop)


def test_an_undamped_model_at_speed_warns_and_a_damped_preset_does_not():
    import warnings

    with pytest.warns(UserWarning, match="undamped"):
        flexring.Model(TABLE2, speed_kmh=80.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flexring.Model(TABLE2)
        damped = flexring.Params.preset("table2", damped=True)
        assert damped.c_w > 0 and damped.c_v > 0
        flexring.Model(damped, speed_kmh=80.0)


def test_the_plot_module_draws_a_notebooks_figures(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import flexring.plot

    int1 = flexring.Params.preset("int1")
    r = flexring.Model(int1).simulate(1500.0)
    fig = flexring.plot.ring_shape(r, int1, scale=3.0)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x_m [mm]" and len(ax.lines) == 3
    # The drawn belt does not cross the drawn road beyond the tread's compression, scaled.
    x, z = ax.lines[1].get_data()
    rx, rz = ax.lines[2].get_data()
    inside = np.abs(x) < 0.9 * np.max(np.abs(rx))
    assert np.min(z[inside] - np.interp(x[inside], rx, rz)) > -3 * 0.5, "belt below the road by mm"
    sig = flexring.signal(int1, "strain", fz_n=1500.0, speed_kmh=60.0, sample_rate_hz=10000.0)
    fig = flexring.plot.signal(sig)
    assert fig.axes[0].get_ylabel() == "strain [µm/m]" and fig.axes[0].get_xlabel() == "t_s [s]"
    assert len(fig.axes[0].patches) == 1  # the patch
    est = flexring.StreamEstimator(int1, 10000.0)
    rec = flexring.signal(int1, "strain", fz_n=1500.0, speed_kmh=60.0, sample_rate_hz=10000.0, revolutions=4.5)
    fig = flexring.plot.estimates(est.push(rec["strain"]) + est.finish())
    assert fig.axes[0].get_ylabel() == "fz_n, fx_n [N]" and len(fig.axes[0].lines) == 2
    fig.savefig(tmp_path / "e.png")
    assert (tmp_path / "e.png").stat().st_size > 1000


def test_lab_sheets_from_characterize_fit_back_in_python(tmp_path):
    cli("characterize", "--preset", "int1", "--fz-n", "1500", "--out-dir", str(tmp_path))
    start = flexring.Params.preset("int1")
    truth = {k: getattr(start, k) for k in ("ei", "k_w", "k_v", "k_x")}
    start = flexring.Params(**dict(start.to_dict(), ei=0.04, k_w=4.2e5, k_v=1.25e5, k_x=4e5))
    sheets = [str(tmp_path / f"{s}.csv") for s in ("deflection", "footprint", "modes", "slip_curve")]
    r = flexring.fit(sheets, list(truth), start, starts=1)
    assert r["converged"], r["warnings"]
    for k, v in truth.items():
        assert r["values"][k] == pytest.approx(v, rel=0.01), k
