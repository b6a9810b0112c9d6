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
