"""Out of the plane (#27): Model.simulate(slip_angle_rad=...) is the CLI's
`simulate --slip-angle-rad`, ISO-signed, with the lateral displacement and twist."""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import flexring

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))


def test_simulate_with_a_slip_angle_matches_the_cli():
    m = flexring.Model(flexring.Params.preset("int1"))
    r = m.simulate(2500.0, slip=0.02, slip_angle_rad=0.04)
    s = r.summary
    assert s["fy_n"] < 0 and s["mz_nm"] > 0 and s["cornering_stiffness_n_per_rad"] > 0
    assert r.u_m.shape == r.phi_rad.shape == r.theta_rad.shape
    assert s["lateral_params"]["k_y_tread"] > 0
    out = subprocess.run(
        [CLI, "simulate", "--preset", "int1", "--fz-n", "2500", "--slip", "0.02",
         "--slip-angle-rad", "0.04", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = json.loads(out)
    for key in ("fy_n", "mz_nm", "pneumatic_trail_m", "cornering_stiffness_n_per_rad", "fx_combined_n"):
        assert s[key] == cli["summary"][key], key
    np.testing.assert_array_equal(r.u_m, np.array(cli["u_m"]))
    np.testing.assert_array_equal(r.theta_rad, np.array(cli["theta_rad"]))


def test_without_a_slip_angle_nothing_lateral_is_said():
    r = flexring.Model(flexring.Params.preset("table2")).simulate(3000.0)
    assert r.u_m is None and r.theta_rad is None and "fy_n" not in r.summary


def test_the_out_of_plane_keys_are_tire_keys():
    p = flexring.Params(preset="table2", k_y=1e6)
    assert p.k_y == 1e6 and flexring.Params.preset("table2").k_y == 0.0
    soft = flexring.Model(flexring.Params.preset("table2")).simulate(3000.0, slip_angle_rad=0.0)
    stiff = flexring.Model(p).simulate(3000.0, slip_angle_rad=0.0)
    assert stiff.summary["cornering_stiffness_n_per_rad"] > soft.summary["cornering_stiffness_n_per_rad"]
    assert stiff.summary["lateral_params"]["k_y"] == 1e6


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(fz_n=3000.0, slip_angle_rad=2.0), "slip_angle_rad"),
        (dict(fz_n=3000.0, slip_angle_rad=float("nan")), "slip_angle_rad"),
        (dict(fz_n=3000.0, slip_angle_rad=0.1, load="concentrated"), "distributed contact pressure"),
        (dict(fz_n=np.array([1000.0, 2000.0]), slip_angle_rad=0.1), "one case"),
    ],
)
def test_bad_lateral_inputs_name_what_was_given(kwargs, needle):
    with pytest.raises((ValueError, TypeError), match=needle):
        flexring.Model(flexring.Params.preset("table2")).simulate(**kwargs)


def test_a_sweep_over_slip_angles_has_the_lateral_columns_with_units():
    t = flexring.sweep(
        flexring.Params.preset("table2"), {"fz_n": [2000.0, 4000.0], "slip_angle_rad": [0.0, 0.05]}
    )
    assert t.num_rows == 4
    fy = t.column("fy_n").to_pylist()
    assert fy[0] == 0.0 and fy[1] < 0.0
    units = {f.name: (f.metadata or {}).get(b"unit") for f in t.schema}
    assert units["cornering_stiffness_n_per_rad"] == b"N/rad"
    assert units["mz_nm"] == b"N m"
    assert units["slip_angle_rad"] == b"rad"
    one = flexring.Model(flexring.Params.preset("table2")).simulate(4000.0, slip_angle_rad=0.05)
    assert t.column("fy_n").to_pylist()[3] == pytest.approx(one.summary["fy_n"], rel=1e-12)


def _cli_record(tmp_path, name, args):
    path = tmp_path / name
    subprocess.run([CLI, "signal", *args, "--out", str(path)], check=True, capture_output=True)
    return path


SIGNAL_ARGS = dict(fz_n=3000.0, speed_kmh=60.0, sample_rate_hz=5000.0, noise=2e-6, seed=3)
CLI_ARGS = ["--preset", "int1", "--fz-n", "3000", "--speed-kmh", "60",
            "--sample-rate-hz", "5000", "--noise", "2e-6", "--seed", "3"]


@pytest.mark.parametrize(
    "sensor, column, extra, cli_extra",
    [
        ("strain", "strain_diff", dict(sensor_offset_lat_m=0.04), ["--sensor-offset-lat-m", "0.04"]),
        ("accel", "a_y_mps2", {}, []),
    ],
)
def test_signal_with_a_slip_angle_is_the_cli_record(tmp_path, sensor, column, extra, cli_extra):
    p = flexring.Params.preset("int1")
    s = flexring.signal(p, sensor, slip_angle_rad=0.02, **SIGNAL_ARGS, **extra)
    assert s[column].shape == s["t_s"].shape
    assert s["summary"]["fy_n"] < 0 and s["summary"]["lateral_params"]["k_y"] > 0
    path = _cli_record(tmp_path, f"{sensor}.csv",
                       ["--sensor", sensor, *CLI_ARGS, "--slip-angle-rad", "0.02", *cli_extra])
    rec = flexring.read_record(str(path))
    assert rec["conditions"]["slip_angle_rad"] == 0.02
    first = "strain" if sensor == "strain" else "a_r_mps2"
    np.testing.assert_array_equal(rec[first], s[first])
    np.testing.assert_array_equal(rec[column], s[column])


def test_signal_without_a_slip_angle_has_no_lateral_channel():
    s = flexring.signal(flexring.Params.preset("int1"), "strain", **SIGNAL_ARGS)
    assert "strain_diff" not in s and "fy_n" not in s["summary"]
    with pytest.raises(ValueError, match="slip_angle_rad"):
        flexring.signal(flexring.Params.preset("int1"), "strain", sensor_offset_lat_m=0.04,
                        **SIGNAL_ARGS)


def test_fit_takes_lateral_record_dicts_as_it_takes_the_files(tmp_path):
    truth = flexring.Params(preset="int1", ei_lat=388.17)
    records, paths = [], []
    for fz, alpha in [(1500.0, 0.01), (3000.0, 0.03)]:
        kw = dict(SIGNAL_ARGS, fz_n=fz)
        s = flexring.signal(truth, "strain", slip_angle_rad=alpha, sensor_offset_lat_m=0.04, **kw)
        records.append({"phi_rad": s["phi_rad"], "strain": s["strain"],
                        "strain_diff": s["strain_diff"], "fz_n": fz, "speed_kmh": 60.0,
                        "slip_angle_rad": alpha, "sensor_offset_lat_m": 0.04})
        paths.append(str(_cli_record(tmp_path, f"r{fz:.0f}.csv",
                                     ["--sensor", "strain", "--preset", "int1", "--set",
                                      "ei_lat=388.17", "--fz-n", str(fz), "--speed-kmh", "60",
                                      "--sample-rate-hz", "5000", "--noise", "2e-6", "--seed",
                                      "3", f"--slip-angle-rad={alpha}",
                                      "--sensor-offset-lat-m", "0.04"])))
    start = flexring.Params(preset="int1", ei_lat=250.0)
    from_files = flexring.fit(paths, ["ei_lat"], start)
    assert from_files["values"]["ei_lat"] == pytest.approx(388.17, rel=2e-3)
    assert len(from_files["records"]) == 4
    from_dicts = flexring.fit(records, ["ei_lat"], start)
    assert from_dicts["values"]["ei_lat"] == pytest.approx(from_files["values"]["ei_lat"], rel=1e-9)
    # The files' rule: a lateral channel needs its slip angle; an accelerometer's a_y goes
    # with an acceleration.
    bare = dict(records[0])
    del bare["slip_angle_rad"]
    with pytest.raises(ValueError, match="slip_angle_rad"):
        flexring.fit([bare], ["ei_lat"], start)
    wrong = dict(records[0])
    wrong["a_y_mps2"] = wrong.pop("strain_diff")
    with pytest.raises(ValueError, match="a_y_mps2"):
        flexring.fit([wrong], ["ei_lat"], start)


@pytest.mark.parametrize("sensor, column, offset", [("strain", "strain_diff", 0.04),
                                                    ("accel", "a_y_mps2", None)])
def test_a_lateral_stream_equals_the_cli_estimate(tmp_path, sensor, column, offset):
    """StreamEstimator(lateral=...) on a record signal made under a slip angle: each
    revolution's keys and values are `flexring estimate --format json`'s on the same file,
    in any chunks; the slip angle within 0.5 mrad and Fy within 2 % of the truth; to_arrow
    has the lateral columns."""
    extra = ["--sensor-offset-lat-m", str(offset)] if offset else []
    path = _cli_record(tmp_path, "rec.csv",
                       ["--sensor", sensor, "--preset", "int1", "--fz-n", "3000", "--speed-kmh",
                        "60", "--sample-rate-hz", "10000", "--revolutions", "5",
                        "--slip-angle-rad", "0.02", "--noise", "5e-6" if offset else "0.5",
                        *extra])
    want = [json.loads(l) for l in subprocess.run(
        [CLI, "estimate", "--input", str(path), "--format", "json"],
        check=True, capture_output=True, text=True).stdout.splitlines()]
    assert len(want) >= 3
    rec = flexring.read_record(str(path))
    first = "strain" if sensor == "strain" else "a_r_mps2"
    y, lat = rec[first], rec[column]
    truth = rec["conditions"]
    assert truth["slip_angle_rad"] == 0.02
    kw = dict(lateral=column, sensor_offset_lat_m=offset) if offset else dict(lateral=column)
    p = flexring.Params.preset("int1")
    for chunk in [777, len(y)]:
        s = flexring.StreamEstimator(p, 10000.0, sensor=sensor, **kw)
        got = []
        for i in range(0, len(y), chunk):
            got += s.push(y[i:i + chunk], lateral=lat[i:i + chunk])
        got += s.finish()
        assert len(got) == len(want)
        for g, w in zip(got, want):
            assert set(g) == set(w)
            for k in w:
                assert w[k] == g[k] or (w[k] is None and math.isnan(g[k])), (k, w[k], g[k])
    fy = flexring.Model(p).simulate(3000.0, slip_angle_rad=0.02).summary["fy_n"]
    for g in got:
        assert abs(g["slip_angle_rad"] - 0.02) < 5e-4
        assert abs(g["fy_n"] - fy) < 0.02 * abs(fy)
    t = flexring.Rows(got).to_arrow()
    assert t.column_names[-7:] == list(flexring._flexring.REVOLUTION_LATERAL_KEYS)
    units = {f.name: (f.metadata or {}).get(b"unit") for f in t.schema}
    assert units["fy_n"] == b"N" and units["slip_angle_rad"] == b"rad"


def test_a_lateral_stream_refuses_what_does_not_fit():
    p = flexring.Params.preset("int1")
    for kw, needle in [
        (dict(lateral="a_y_mps2"), 'beside sensor="strain" is "strain_diff"'),
        (dict(lateral="strain_diff"), "sensor_offset_lat_m"),
        (dict(lateral="strain_diff", sensor_offset_lat_m=-0.04), "positive"),
        (dict(sensor_offset_lat_m=0.04), "lateral="),
    ]:
        with pytest.raises(ValueError, match=needle):
            flexring.StreamEstimator(p, 10000.0, **kw)
    s = flexring.StreamEstimator(p, 10000.0, lateral="strain_diff", sensor_offset_lat_m=0.04)
    with pytest.raises(ValueError, match="lateral="):
        s.push(np.zeros(10))
    with pytest.raises(ValueError, match="lateral channel"):
        flexring.StreamEstimator(p, 10000.0).push(np.zeros(10), lateral=np.zeros(10))


def test_a_missing_lateral_channel_costs_the_lateral_estimate_only(tmp_path):
    """A gauge pair's strain is their mean: with every lateral sample missing (NaN, or blank
    cells in a file) the in-plane estimates stand and each revolution says why it has no
    lateral one."""
    p = flexring.Params.preset("int1")
    s = flexring.signal(p, "strain", fz_n=3000.0, speed_kmh=60.0, sample_rate_hz=10000.0,
                        revolutions=6, slip_angle_rad=0.02, sensor_offset_lat_m=0.04, noise=5e-6)
    st = flexring.StreamEstimator(p, 10000.0, lateral="strain_diff", sensor_offset_lat_m=0.04)
    got = st.push(s["strain"], lateral=np.full_like(s["strain"], np.nan)) + st.finish()
    assert len(got) >= 4
    for r in got:
        assert abs(r["fz_n"] - 3000.0) < 30.0, r
        assert "slip_angle_rad" not in r and r["lateral_error"], r
    path = _cli_record(tmp_path, "rec.csv",
                       ["--sensor", "strain", "--preset", "int1", "--fz-n", "3000", "--speed-kmh",
                        "60", "--sample-rate-hz", "10000", "--revolutions", "6",
                        "--slip-angle-rad", "0.02", "--sensor-offset-lat-m", "0.04"])
    lines = path.read_text().splitlines()
    blank = tmp_path / "blank.csv"
    blank.write_text("\n".join(l if l.startswith("#") or l.startswith("t_s")
                               else l.rsplit(",", 1)[0] + "," for l in lines) + "\n")
    out = subprocess.run([CLI, "estimate", "--input", str(blank), "--format", "json"],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    assert len(out) >= 4
    for l in map(json.loads, out):
        assert abs(l["fz_n"] - 3000.0) < 30.0 and l["lateral_error"], l


def test_past_saturation_the_slip_angle_is_left_empty(tmp_path):
    """A patch that slides whole does not tell its slip angle: estimate leaves it empty (CSV)
    or null (JSON) and keeps Fy, the friction limit."""
    path = _cli_record(tmp_path, "e.csv",
                       ["--sensor", "strain", "--preset", "table2", "--fz-n", "3000",
                        "--speed-kmh", "60", "--sample-rate-hz", "5000", "--revolutions", "4",
                        "--slip-angle-rad", "0.5", "--sensor-offset-lat-m", "0.04",
                        "--noise", "1e-6", "--seed", "1"])
    out = subprocess.run([CLI, "estimate", "--input", str(path), "--format", "json"],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    assert len(out) >= 2
    for l in map(json.loads, out):
        assert "slip_angle_rad" not in l or l["slip_angle_rad"] is None, l
        assert abs(l["fy_n"] + 0.8 * l["fz_n"]) < 0.01 * l["fz_n"], l
