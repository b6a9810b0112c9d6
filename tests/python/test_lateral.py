"""Out of the plane (#27): Model.simulate(slip_angle_rad=...) is the CLI's
`simulate --slip-angle-rad`, ISO-signed, with the lateral displacement and twist."""

import json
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
