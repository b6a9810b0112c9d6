"""The Python package against the CLI, its errors, and numpy dtype/shape handling.

Run after building the wheel (see README): ``python -m pytest tests/python``. The CLI binary
is taken from $FLEXRING_BIN or target/release/flexring.
"""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import flexring

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))


def cli(*args):
    out = subprocess.run([BIN, *args], check=True, capture_output=True, text=True)
    return out.stdout


def test_simulate_matches_the_cli():
    cases = [
        ([], {}),
        (["--slip", "-0.15", "--speed-kmh", "60"], {"slip": -0.15}),
        (["--preset", "int1", "--fz-n", "1000", "--load", "concentrated"], {"fz_n": 1000.0, "load": "concentrated"}),
    ]
    for args, kw in cases:
        j = json.loads(cli("simulate", "--format", "json", *args))
        preset = "int1" if "int1" in args else "table2"
        speed = 60.0 if "60" in args else 0.0
        model = flexring.Model(flexring.Params.preset(preset), speed_kmh=speed)
        r = model.simulate(kw.pop("fz_n", 3000.0), **kw)
        for col in ["w_m", "v_m", "strain", "x_m", "z_m", "phi_rad"]:
            np.testing.assert_allclose(getattr(r, col), j[col], rtol=1e-12, atol=1e-18, err_msg=f"{args} {col}")
        for key in j["summary"]:
            if key not in ("sensor_offset_m", "params_source", "params"):
                assert key in r.summary, key
        for key in ["fz_n", "fx_n", "patch_half_angle_rad", "contact_length_m", "rim_lowering_m", "modes", "load_steps"]:
            assert r.summary[key] == pytest.approx(j["summary"][key], rel=1e-12, abs=1e-12), key


def test_signal_matches_the_cli():
    csv = cli("signal", "--sensor", "accel", "--speed-kmh", "60", "--sample-rate-hz", "10000", "--modes", "30")
    rows = [l for l in csv.splitlines() if not l.startswith("#")]
    assert rows[0] == "t_s,phi_rad,a_r_mps2,a_t_mps2"
    data = np.array([[float(x) for x in r.split(",")] for r in rows[1:]])
    s = flexring.signal(flexring.Params.preset("table2"), "accel", 3000.0, 60.0, 10000.0, modes=30)
    np.testing.assert_allclose(s["t_s"], data[:, 0], rtol=1e-15)
    np.testing.assert_allclose(s["a_r_mps2"], data[:, 2], rtol=1e-12)
    np.testing.assert_allclose(s["a_t_mps2"], data[:, 3], rtol=1e-9, atol=1e-9)
    assert s["features"]["peak_to_peak_a_r_mps2"] > 100.0


def test_params_round_trip_and_repr(tmp_path):
    p = flexring.Params.preset("int2")
    d = p.to_dict()
    assert d["p0"] == 2.6e5 and len(d) == 22
    assert flexring.Params(**d) == p
    f = tmp_path / "p.toml"
    f.write_text(p.to_toml())
    assert flexring.Params.from_toml(str(f)) == p
    assert flexring.Params(preset="int2", k_w=5e5).k_w == 5e5
    assert "[N/m^2]" in repr(p) and "[Pa]" in repr(p)
    model = flexring.Model(p)
    r = model.simulate(1000.0)
    assert "rim_lowering_m=" in repr(r) and "contact_length_m=" in repr(r)
    assert "modes" in repr(model)


def test_a_tire_with_the_papers_13_keys_takes_the_preset_tread_and_warns(tmp_path):
    p = flexring.Params.preset("int1")
    later = ("k_t", "e_t", "nu_t", "t_t", "ei_lat", "gj", "k_y", "k_theta", "k_y_tread")
    old = {k: v for k, v in p.to_dict().items() if k not in later}
    assert len(old) == 13
    with pytest.warns(UserWarning, match="gives no k_t, e_t, nu_t, t_t"):
        q = flexring.Params(**old)
    assert q == p
    f = tmp_path / "old.toml"
    f.write_text("".join(f"{k} = {v!r}\n" for k, v in old.items()))
    with pytest.warns(UserWarning, match="old.toml gives no k_t"):
        assert flexring.Params.from_toml(str(f)) == p
    for load in ("distributed", "concentrated", "unilateral"):
        a = flexring.Model(q).simulate(1500.0, load=load).summary["rim_lowering_m"]
        b = flexring.Model(p).simulate(1500.0, load=load).summary["rim_lowering_m"]
        assert a == b, load


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda: flexring.Params.preset("table9"), "table9"),
        (lambda: flexring.Params(k_w=5e5), "missing keys"),
        (lambda: flexring.Params(preset="table2", k_w=-1.0), "k_w"),
        (lambda: flexring.Params(preset="table2", k_q=1.0), "k_q"),
        (lambda: flexring.Model(flexring.Params.preset("table2"), modes=0), "modes"),
        (lambda: flexring.Model(flexring.Params.preset("table2")).simulate(-5.0), "fz_n"),
        (lambda: flexring.Model(flexring.Params.preset("table2")).simulate(3000.0, slip=2.0), "slip"),
        (lambda: flexring.Model(flexring.Params.preset("table2")).simulate(3000.0, patch_half_angle_rad=2.0), "patch"),
        (lambda: flexring.Model(flexring.Params.preset("table2")).simulate(3000.0, load="spread"), "load"),
        (lambda: flexring.Model(flexring.Params.preset("table2")).simulate(3000.0, phi_rad=np.zeros((3, 3))), "1-D"),
        (lambda: flexring.signal(flexring.Params.preset("table2"), "radar", 3000.0, 60.0, 1e4), "sensor"),
        (lambda: flexring.signal(flexring.Params.preset("table2"), "strain", 3000.0, 60.0, 300.0), "at least"),
        (lambda: flexring.Params.from_toml("/nonexistent.toml"), "nonexistent"),
    ],
)
def test_errors_are_value_errors_with_the_rust_message(make, needle):
    with pytest.raises(ValueError, match=needle):
        make()


def test_dtype_and_shape_handling():
    model = flexring.Model(flexring.Params.preset("table2"))
    ref = model.simulate(3000.0, phi_rad=np.linspace(-1.0, 1.0, 21))
    for phi in [
        np.linspace(-1.0, 1.0, 21).astype(np.float32),  # other dtype
        np.linspace(-1.0, 1.0, 41)[::2],  # non-contiguous view
        list(np.linspace(-1.0, 1.0, 21)),  # a list
    ]:
        r = model.simulate(3000.0, phi_rad=phi)
        assert r.w_m.dtype == np.float64 and r.w_m.shape == (21,)
        np.testing.assert_allclose(r.w_m, ref.w_m, rtol=1e-6 if getattr(phi, "dtype", None) == np.float32 else 1e-15)
    r = model.simulate(3000.0, phi_rad=[0, 1, 2])  # integers
    assert r.strain.shape == (3,)
    assert model.simulate(3000.0, phi_rad=[]).w_m.shape == (0,)


def test_fit_recovers_parameters_from_dict_records():
    truth = flexring.Params.preset("int1")
    phi = np.linspace(-math.pi, math.pi, 720, endpoint=False)
    recs = []
    for fz, v in [(500.0, 10.0), (1000.0, 30.0)]:
        r = flexring.Model(truth, modes=30, speed_kmh=v).simulate(fz, phi_rad=phi)
        recs.append({"phi_rad": r.phi_rad, "strain": r.strain, "fz_n": fz, "speed_kmh": v, "name": f"{fz} N"})
    start = flexring.Params(preset="int1", ei=0.039, k_w=3.5e5, k_v=1.3e5)
    report = flexring.fit(recs, ["ei", "k_w", "k_v"], start, modes=30)  # the records' modes
    for key, want in [("ei", 0.03), ("k_w", 5e5), ("k_v", 1e5)]:
        assert report["values"][key] == pytest.approx(want, rel=5e-3)
    assert report["params"].ei == pytest.approx(0.03, rel=5e-3)
    assert len(report["records"]) == 2 and report["rmse"] < 1e-9


def test_estimator_recovers_the_load_from_a_signal():
    params = flexring.Params.preset("int1")
    s = flexring.signal(params, "strain", 1500.0, 60.0, 10_000.0, slip=-0.08, noise=2e-5, seed=1)
    n = int(round(2 * math.pi * params.radius / (60 / 3.6) * 10_000))
    est = flexring.Estimator(params, "strain")
    e = est.estimate(s["strain"][:n], 10_000.0, speed_kmh=60.0)
    assert e["fz_n"] == pytest.approx(1500.0, rel=0.02)
    assert e["fx_n"] == pytest.approx(s["summary"]["fx_n"], abs=0.03 * 1500.0)
    assert e["flags"] == []
    assert est.baseline(s["strain"][:n], 10_000.0, 60.0)["fz_n"] > 0
    with pytest.raises(ValueError, match="samples"):
        est.estimate([1.0, 2.0], 10_000.0)


def test_old_keyword_names_warn_and_give_the_same_result():
    model = flexring.Model(flexring.Params.preset("table2"))
    new = model.simulate(fz_n=2000.0, patch_half_angle_rad=0.25, phi_rad=[0.0, 0.1])
    with pytest.warns(DeprecationWarning) as seen:
        old = model.simulate(fz=2000.0, patch=0.25, phi=[0.0, 0.1])
    told = " ".join(str(w.message) for w in seen)
    for new_name in ("fz_n", "patch_half_angle_rad", "phi_rad"):
        assert f"use `{new_name}`" in told, told
    np.testing.assert_array_equal(new.w_m, old.w_m)
    with pytest.warns(DeprecationWarning, match="w_m"):
        np.testing.assert_array_equal(old.w, new.w_m)
    with pytest.raises(TypeError, match="not both"):
        model.simulate(fz_n=1.0, fz=1.0)
    with pytest.raises(TypeError, match="fz_n"):
        model.simulate()
    p = flexring.Params.preset("table2")
    with pytest.warns(DeprecationWarning) as seen:
        s_old = flexring.signal(p, "strain", fz=1000.0, speed_kmh=60.0, sample_rate=5000.0, modes=30)
    assert {str(w.message).split("`")[3] for w in seen} == {"fz_n", "sample_rate_hz"}
    s_new = flexring.signal(p, "strain", fz_n=1000.0, speed_kmh=60.0, sample_rate_hz=5000.0, modes=30)
    np.testing.assert_array_equal(s_old["strain"], s_new["strain"])


def test_params_attributes_are_settable_and_validated():
    p = flexring.Params.preset("int1")
    p.p0 = 1.3e5
    assert p.p0 == 1.3e5 and p.to_dict()["p0"] == 1.3e5
    with pytest.raises(ValueError, match="k_w"):
        p.k_w = -1.0
    assert p.k_w == flexring.Params.preset("int1").k_w  # unchanged after a refusal
    with pytest.raises(AttributeError, match="k_q"):
        p.k_q = 1.0
    with pytest.raises(AttributeError):
        _ = p.k_q


def test_dicts_use_the_cli_keys():
    # The estimate dict has the keys of the CLI's JSON lines; flags are names.
    params = flexring.Params.preset("int1")
    s = flexring.signal(params, "strain", 1500.0, 60.0, 10_000.0)
    n = int(round(2 * math.pi * params.radius / (60 / 3.6) * 10_000))
    e = flexring.Estimator(params).estimate(s["strain"][:n], 10_000.0, speed_kmh=60.0)
    for key in ["fz_n", "fz_se_n", "fx_n", "fx_se_n", "slip", "contact_length_m", "rim_lowering_m", "rms", "speed_kmh", "flags"]:
        assert key in e, key
    assert isinstance(e["flags"], list)
    modes = flexring.Model(params).modes()
    assert "natural_frequency_hz" in modes and "k_n_n_per_m2" in modes


def test_sliding_slip_is_none_and_gravity_is_an_accelerometer_option():
    params = flexring.Params.preset("int1")
    n = int(round(2 * math.pi * params.radius / (60 / 3.6) * 10_000))
    # On the paper's parabola: its sliding zone is the one the flag's rule is stated for.
    s = flexring.signal(params, "strain", 1500.0, 60.0, 10_000.0, slip=0.3, noise=2e-5, seed=2,
                        load="distributed")
    e = flexring.Estimator(params, load="distributed").estimate(s["strain"][:n], 10_000.0,
                                                                speed_kmh=60.0)
    # Not identifiable: null in JSON, NaN in Python (as every undefined number there).
    assert math.isnan(e["slip"]) and math.isnan(e["slip_se"])
    assert "sliding" in e["flags"]
    assert abs(e["fx_n"] - s["summary"]["fx_n"]) < 0.03 * 1500.0, (e, s["summary"])
    a = flexring.signal(params, "accel", 1500.0, 60.0, 10_000.0, gravity=True, noise=20.0, seed=3)
    e = flexring.Estimator(params, "accel", gravity=True).estimate(a["a_r_mps2"][:n], 10_000.0, speed_kmh=60.0)
    assert abs(e["fz_n"] - 1500.0) < 0.03 * 1500.0 and "misfit" not in e["flags"], e
    ignored = flexring.Estimator(params, "accel").estimate(a["a_r_mps2"][:n], 10_000.0, speed_kmh=60.0)
    assert ignored["rms"] > 1.1 * e["rms"], (ignored["rms"], e["rms"])
    with pytest.raises(ValueError, match="gravity"):
        flexring.Estimator(params, "strain", gravity=True)


def read_record(path):
    """The t_s and signal columns of a `flexring signal` CSV, and its header."""
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if not l.startswith("#")]
    cols = lines[0].split(",")
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    return cols, data


def same(a, b):
    """CLI JSON (null for non-finite) against a Python dict (NaN)."""
    if a is None:
        return isinstance(b, float) and math.isnan(b)
    return a == b


def test_stream_estimator_equals_the_cli_whatever_the_chunks(tmp_path):
    rec = tmp_path / "rec.csv"
    cli("signal", "--sensor", "strain", "--preset", "int1", "--fz-n", "1500", "--slip", "-0.05",
        "--speed-kmh", "60", "--sample-rate-hz", "10000", "--revolutions", "8.3",
        "--noise", "2e-5", "--seed", "5", "--out", str(rec))
    cols, data = read_record(rec)
    assert data[0, 0] == 0.0
    y = data[:, cols.index("strain")]
    want = [json.loads(l) for l in cli("estimate", "--input", str(rec), "--format", "json").splitlines()]
    assert len(want) >= 6
    p = flexring.Params.preset("int1")
    for chunk in [1, 333, 5000, len(y)]:
        s = flexring.StreamEstimator(p, 10000.0)
        got = []
        for i in range(0, len(y), chunk):
            got += s.push(y[i:i + chunk])
        got += s.finish()
        assert len(got) == len(want), chunk
        for g, w in zip(got, want):
            assert set(g) == set(w)
            for k in w:
                assert same(w[k], g[k]), (chunk, k, w[k], g[k])
    assert abs(got[0]["fz_n"] - 1500.0) < 0.02 * 1500.0
    assert s.samples == len(y)


def test_stream_estimator_refuses_what_the_cli_refuses():
    p = flexring.Params.preset("int1")
    for bad in [float("nan"), 0.0, -1.0]:
        with pytest.raises(ValueError, match="sample_rate_hz"):
            flexring.StreamEstimator(p, bad)
    with pytest.raises(ValueError, match="speed_kmh"):
        flexring.StreamEstimator(p, 10000.0, speed_kmh=float("nan"))


def test_stream_estimator_takes_a_wrapped_or_holed_wheel_angle(tmp_path):
    # #24 item 18: a wrapped angle is unwrapped; NaN cells cost no revolution, the ones the
    # angle cannot serve take theirs from the passages and are counted.
    rec = tmp_path / "a.csv"
    cli("signal", "--sensor", "strain", "--preset", "int1", "--fz-n", "1500", "--speed-kmh", "60",
        "--sample-rate-hz", "10000", "--revolutions", "8", "--noise", "2e-5", "--out", str(rec))
    cols, data = read_record(rec)
    y, phi = data[:, cols.index("strain")], data[:, cols.index("phi_rad")]
    angle = np.unwrap(phi)
    p = flexring.Params.preset("int1")
    wrapped = np.angle(np.exp(1j * angle))
    holed = angle.copy()
    holed[500::997] = np.nan
    results = {}
    for name, a in [("clean", angle), ("wrapped", wrapped), ("holed", holed)]:
        s = flexring.StreamEstimator(p, 10000.0)
        revs = s.push(y, wheel_angle_rad=a) + s.finish()
        results[name] = (revs, s.angle_fallbacks)
    clean, none = results["clean"]
    assert none == 0 and len(clean) >= 6
    revs, n = results["wrapped"]
    assert n == 0 and len(revs) == len(clean)
    # The same revolutions, to the rounding of the unwrapped angles (θ + 2πk).
    assert all(abs(a["fz_n"] - b["fz_n"]) < 1e-9 * b["fz_n"] for a, b in zip(revs, clean))
    revs, n = results["holed"]
    assert n >= 1 and len(revs) >= len(clean) - 1
    assert all(abs(r["fz_n"] - 1500.0) < 0.02 * 1500.0 and r["flags"] == [] for r in revs), revs


def test_stream_estimator_takes_a_pressure_per_sample(tmp_path):
    rec = tmp_path / "p13.csv"
    cli("signal", "--sensor", "strain", "--preset", "int1", "--set", "p0=130000", "--fz-n", "1500",
        "--speed-kmh", "60", "--sample-rate-hz", "10000", "--revolutions", "6.3", "--noise", "2e-5",
        "--out", str(rec))
    cols, data = read_record(rec)
    y = data[:, cols.index("strain")]
    p = flexring.Params.preset("int1")  # 1.0 bar
    s = flexring.StreamEstimator(p, 10000.0, p0_range_pa=(0.7e5, 1.5e5))
    revs = s.push(y, p0_pa=np.full(len(y), 1.3e5)) + s.finish()
    assert len(revs) >= 3
    for r in revs:
        assert r["p0_pa"] == 1.3e5
        assert abs(r["fz_n"] - 1500.0) < 0.02 * 1500.0, r
    off = flexring.StreamEstimator(p, 10000.0).push(y)
    assert all(abs(r["fz_n"] - 1500.0) > 0.05 * 1500.0 for r in off)
    with pytest.raises(ValueError, match="p0_pa"):
        flexring.StreamEstimator(p, 10000.0).push(y[:100], p0_pa=np.full(99, 1e5))


def test_read_record_reads_odd_files_like_the_cli(tmp_path):
    plain = tmp_path / "plain.csv"
    plain.write_text("# fz_n=1500\nt_s,strain\n0.0,1.5e-4\n0.001,2.5e-4\n")
    odd = tmp_path / "odd.csv"
    odd.write_bytes("\ufeff# fz_n=1500\r\n\"Time [ms]\";\"Strain [ue]\";extra\r\n0;150;1\r\n1;250;2\r\n".encode())
    a, b = flexring.read_record(str(plain)), flexring.read_record(str(odd))
    assert np.allclose(a["t_s"], b["t_s"]) and np.allclose(a["strain"], b["strain"], rtol=1e-12)
    assert b["conditions"] == {"fz_n": 1500.0} and b["ignored"] == ["extra"]
    named = tmp_path / "named.csv"
    named.write_text("zeit,dehnung\n0,150\n1,250\n")
    c = flexring.read_record(str(named), time_column="zeit", time_unit="ms",
                             signal_column="dehnung", signal_unit="ue", sensor="strain")
    assert np.allclose(c["strain"], a["strain"], rtol=1e-12)
    with pytest.raises(ValueError, match="two signal columns"):
        bad = tmp_path / "bad.csv"
        bad.write_text("t_s,strain,dz_m\n0,1,1\n")
        flexring.read_record(str(bad))


def test_python_refuses_what_the_cli_refuses():
    p = flexring.Params.preset("int1")
    m = flexring.Model(p, modes=30)
    with pytest.raises(ValueError, match="phi_rad"):
        m.simulate(fz_n=1000.0, phi_rad=[0.0, float("nan")])
    with pytest.raises(ValueError, match="not both"):
        m.simulate(fz_n=1000.0, patch_half_angle_rad=0.2, patch_length_m=0.1)
    e = flexring.Estimator(p)
    s = flexring.signal(p, "strain", fz_n=1000, speed_kmh=30, sample_rate_hz=10_000)
    for bad in [0.0, float("nan")]:
        with pytest.raises(ValueError, match="speed_kmh"):
            e.baseline(s["strain"], 10_000.0, bad)
    p.k_v = 1e-170
    with pytest.raises(ValueError, match="singular"):
        flexring.Model(p, modes=30)


def outside(rule):
    """Values each rule refuses: non-finite, and just outside each bound."""
    lo = rule["min"] if not rule["min_allowed"] else rule["min"] - max(1.0, abs(rule["min"])) * 1e-3
    hi = rule["max"] * 2.0 + 1.0
    return [float("nan"), float("inf"), lo, hi]


def test_python_and_the_cli_refuse_by_the_one_table():
    p = flexring.Params.preset("int1")
    rules = {r["id"]: r for r in flexring.limits()}
    # Where each rule's input enters, in Python and in the CLI.
    py = {
        "fz_n": lambda v: flexring.Model(p, modes=30).simulate(fz_n=v),
        "slip": lambda v: flexring.Model(p, modes=30).simulate(fz_n=1000.0, slip=v),
        "speed_kmh": lambda v: flexring.Model(p, modes=30, speed_kmh=v),
        "rolling_speed_kmh": lambda v: flexring.signal(p, "strain", fz_n=1000, speed_kmh=v, sample_rate_hz=10_000),
        "sample_rate_hz": lambda v: flexring.StreamEstimator(p, v),
        "min_speed_kmh": lambda v: flexring.StreamEstimator(p, 10_000.0, min_speed_kmh=v),
        "max_acceleration_mps2": lambda v: flexring.StreamEstimator(p, 10_000.0, max_acceleration_mps2=v),
    }
    cli_args = {
        "fz_n": lambda v: ["simulate", "--modes", "30", f"--fz-n={v}"],
        "slip": lambda v: ["simulate", "--modes", "30", f"--slip={v}"],
        "speed_kmh": lambda v: ["simulate", "--modes", "30", f"--speed-kmh={v}"],
        "revolutions": lambda v: ["signal", "--sensor", "strain", "--speed-kmh", "30", "--sample-rate-hz", "10000", f"--revolutions={v}"],
        "mount_angle_rad": lambda v: ["signal", "--sensor", "strain", "--speed-kmh", "30", "--sample-rate-hz", "10000", f"--mount-angle-rad={v}"],
    }
    for rid, make in py.items():
        r = rules[rid]
        for v in outside(r):
            with pytest.raises(ValueError, match=r["name"]):
                make(v)
    for rid, args in cli_args.items():
        r = rules[rid]
        for v in outside(r):
            out = subprocess.run([BIN, *args(v)], capture_output=True, text=True)
            assert out.returncode != 0, (rid, v)
            assert r["reason"] in out.stderr or "invalid value" in out.stderr, (rid, v, out.stderr)


def test_with_tread_chooses_the_tread_model():
    p = flexring.Params.preset("int1")
    w = p.with_tread("winkler")
    assert w.k_t == p.e_t * p.b / p.t_t and p.k_t == 0.0
    assert w.with_tread("layer") == p
    rl = lambda q: flexring.Model(q).simulate(fz_n=3000.0).summary["rim_lowering_m"]
    assert rl(w) > rl(p)
    with pytest.raises(ValueError, match="winkler"):
        p.with_tread("pasternak")


def test_the_result_repr_uses_the_names():
    r = flexring.Model(flexring.Params.preset("table2")).simulate(fz_n=3000.0)
    text = repr(r)
    for name in ["fz_n=", "fx_n=", "patch_half_angle_rad=", "contact_length_m=", "rim_lowering_m="]:
        assert name in text, text
    assert "fz=" not in text and "fx=" not in text, text


def test_every_public_class_and_function_has_a_docstring():
    import inspect
    from flexring import _flexring
    missing = [n for n, o in vars(_flexring).items()
               if not n.startswith("_") and (inspect.isclass(o) or callable(o))
               and not (o.__doc__ or "").strip()]
    assert not missing, missing


def test_the_wheel_reads_parquet_records(tmp_path):
    # #25 item 1: the wheel built the README's way has every feature the README shows; a
    # Parquet record reads as its CSV twin.
    csv, pq = tmp_path / "r.csv", tmp_path / "r.parquet"
    for out in (csv, pq):
        cli("signal", "--sensor", "strain", "--preset", "int1", "--fz-n", "1500", "--speed-kmh", "60",
            "--sample-rate-hz", "10000", "--revolutions", "2", "--noise", "2e-5", "--out", str(out))
    a, b = flexring.read_record(str(csv)), flexring.read_record(str(pq))
    assert np.array_equal(a["t_s"], b["t_s"]) and np.array_equal(a["strain"], b["strain"])
    assert a["conditions"]["fz_n"] == b["conditions"]["fz_n"]
